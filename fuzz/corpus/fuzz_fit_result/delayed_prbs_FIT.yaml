# Written by `jointdyn fit`: a joint model identified from data; `fit:` holds how well it is
# determined. Load it with margins, bode, sweep, design or simulate.
joint:
  name: "fitted"
  inertia_kg_m2: 0.05001407266906089   # +- 6.95e-06 (1 sigma)
  damping_Nms_per_rad: 0.500076907072173   # +- 4.19e-05 (1 sigma)
  resistance_ohm: 1.1999861831525893   # +- 2.39e-05 (1 sigma)
  inductance_H: 0.010000317131809825   # +- 3.25e-07 (1 sigma)
  torque_constant_Nm_per_A: 0.5001245443365805   # +- 6.37e-05 (1 sigma)
  back_emf_V_s_per_rad: 0.5001245443365805   # +- 6.37e-05 (1 sigma)
  gear_ratio: 1
  loop_gain_V_per_rad: 1
  back_emf_convention: physical
fit:
  method: "output-error, exact ZOH, Levenberg-Marquardt (Ceres)"
  status: converged
  message: "all free parameters identified"
  data_files: ["datasets/delayed_prbs.csv"]
  config: "datasets/delayed_prbs.yaml"
  ke_tied_to_kt: true
  identifiable: true
  undetermined: []
  parameters:
    J: {value: 0.05001407266906089, std: 6.95233713677274e-06, identifiable: true, fixed: false, unit: "kg m^2"}
    B: {value: 0.500076907072173, std: 4.1928259481023395e-05, identifiable: true, fixed: false, unit: "N m s/rad"}
    R: {value: 1.1999861831525893, std: 2.394248146571506e-05, identifiable: true, fixed: false, unit: "ohm"}
    L: {value: 0.010000317131809825, std: 3.250881816666237e-07, identifiable: true, fixed: false, unit: "H"}
    Kt: {value: 0.5001245443365805, std: 6.365215203153612e-05, identifiable: true, fixed: false, unit: "N m/A"}
    Ke: {value: 0.5001245443365805, std: 6.365215203153612e-05, identifiable: true, fixed: false, unit: "V s/rad"}
  input_delay: {samples: 2, seconds: 0.0020000000000000018, estimated: true, std_samples: 0.006116439502978098}
  combinations:
    b0: {value: 999.9359332493145, std: 0.037819143314078624, determined: true, unit: "rad/(V s^3)"}
    a1: {value: 129.9935368648157, std: 0.004832011388963214, determined: true, unit: "1/s"}
    a0: {value: 1699.8875145944244, std: 0.06401058034906487, determined: true, unit: "1/s^2"}
    dc_gain: {value: 0.5882365301611672, std: 1.0583488533514892e-06, determined: true, unit: "rad/s/V"}
    tau1: {value: 0.06779453619252845, std: 7.835998315271186e-07, determined: true, unit: "s"}
    tau2: {value: 0.008677310178924452, std: 3.706994691863758e-07, determined: true, unit: "s"}
  fit_percent:
    position: 99.99217700276294
    current: 99.92520667886889
  rms:
    position: 9.65417969610833e-05
    current: 0.010085752034481137
  solver: {iterations: 579, starts: 1, time_s: 0.299023783, termination: "CONVERGENCE", reduced_chi2: 0.9999204405897345}
