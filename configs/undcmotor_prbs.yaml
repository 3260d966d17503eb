# UNDCMotor lab kit (measured; ../shared/data/real/undcmotor/README.md): PRBS on the voltage
# around 0.39 V, output-shaft speed in deg/s at 50 Hz. Speed only, around an operating point:
# only the velocity transfer function's combinations are determined (dc_gain, tau1, tau2);
# every physical parameter is reported not identifiable.
#   jointdyn fit configs/undcmotor_prbs.yaml --format json
data:
  files: [../../shared/data/real/undcmotor/DCmotor_prbs_open_exp.csv]   # relative to this file
  columns: {time: t, voltage: u, velocity: y}
  units: {time: s, voltage: V, velocity: deg/s}
  remove_mean: true        # operating point removed (the kit's own fit does the same)
identify:
  name: undcmotor
  estimate_x0: true        # the mean-removed record does not start at rest
