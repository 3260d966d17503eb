# EMPS: Electro-Mechanical Positioning System (Janot, Gautier, Brunot 2019, nonlinearbenchmark.org).
# A current-driven Maxon motor moving a load through a ball screw: a prismatic joint, in closed
# loop, logged at 1 kHz. Recordings: ../shared/data/real/emps/ (not copied into this repo).
#   jointdyn fit configs/emps.yaml --data ../shared/data/real/emps/emps_train.csv --out emps_fit.yaml
#   jointdyn validate emps_fit.yaml --data ../shared/data/real/emps/emps_test_pulses.csv
# Model (IDIM-LS): gtau * vir = M q'' + Fv q' + Fc sign(q') + offset, reported as J, B, Fc, offset.
experiment:
  name: EMPS
  input: force                    # gain * logged input is the force on the load [N]
  drive_gain: 35.15065188248547   # gtau [N/V]: force = gtau * vir (stored in the benchmark's MAT files)
  joint_type: prismatic           # positions in m, forces in N, mass in kg
  position_unit: m
  columns:
    time: t_s
    position: qm_m                # measured load position (motor encoder)
    input: vir_V                  # controller output [V], saturated at +-10 V
    reference: qg_m               # reference position of the closed loop
  friction:
    viscous: true                 # B (Fv)
    coulomb: true                 # Fc sign(q')
    offset: true
    asymmetric: false             # true: B_pos, Fc_pos, B_neg, Fc_neg (then offset: false)
  filter:                         # zero-phase Butterworth on the position (filtfilt)
    order: 4
    cutoff_Hz: 100
  decimation: 10                  # parallel decimation of regressor and force (MATLAB decimate)
  edge_samples: 50                # dropped at each end after differentiation
  controller:                     # v = kp kv (qg - q) - kv q', |v| <= 10 V (for closed-loop simulation)
    kp_1_s: 160.18
    kv: 243.45                    # [V/(m/s)]
    saturation: 10                # [V]
    added_input_column: pulses_N  # added to v before saturation (the pulses record only; absent: 0)
