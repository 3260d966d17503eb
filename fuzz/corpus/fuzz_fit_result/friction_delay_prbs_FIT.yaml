# Written by `jointdyn fit`: a joint model identified from data; `fit:` holds how well it is
# determined. Load it with margins, bode, sweep, design or simulate.
joint:
  name: "fitted"
  inertia_kg_m2: 0.0010002305946954055   # +- 1.43e-07 (1 sigma)
  damping_Nms_per_rad: 0.001999434758921269   # +- 4.17e-07 (1 sigma)
  resistance_ohm: 2.4999313771430436   # +- 6.61e-05 (1 sigma)
  inductance_H: 0.003998838636075226   # +- 6.62e-07 (1 sigma)
  torque_constant_Nm_per_A: 0.10001730849105264   # +- 1.33e-05 (1 sigma)
  back_emf_V_s_per_rad: 0.10001730849105264   # +- 1.33e-05 (1 sigma)
  gear_ratio: 1
  loop_gain_V_per_rad: 1
  back_emf_convention: physical
fit:
  method: "output-error, exact ZOH, Levenberg-Marquardt (Ceres)"
  status: converged
  message: "all free parameters identified"
  data_files: ["datasets/friction_delay_prbs.csv"]
  config: "datasets/friction_delay_prbs.yaml"
  ke_tied_to_kt: true
  identifiable: true
  undetermined: []
  parameters:
    J: {value: 0.0010002305946954055, std: 1.4258903142363793e-07, identifiable: true, fixed: false, unit: "kg m^2"}
    B: {value: 0.001999434758921269, std: 4.170056624504398e-07, identifiable: true, fixed: false, unit: "N m s/rad"}
    R: {value: 2.4999313771430436, std: 6.612771392585631e-05, identifiable: true, fixed: false, unit: "ohm"}
    L: {value: 0.003998838636075226, std: 6.618545643533307e-07, identifiable: true, fixed: false, unit: "H"}
    Kt: {value: 0.10001730849105264, std: 1.330419710405415e-05, identifiable: true, fixed: false, unit: "N m/A"}
    Ke: {value: 0.10001730849105264, std: 1.330419710405415e-05, identifiable: true, fixed: false, unit: "V s/rad"}
    Fc: {value: 0.020005529105741836, std: 4.069637585593253e-06, identifiable: true, fixed: false, unit: "N m", meaning: "Coulomb friction"}
    offset: {value: 0.3000107942835239, std: 1.7520066046880365e-05, identifiable: true, fixed: false, unit: "V", meaning: "voltage offset"}
  input_delay: {samples: 3, seconds: 0.0030000000000000027, estimated: true, std_samples: 0.005917516225558356}
  combinations:
    b0: {value: 25005.822801965747, std: 4.107249943476721, determined: true, unit: "rad/(V s^3)"}
    a1: {value: 627.1633289241984, std: 0.10482858464048184, determined: true, unit: "1/s"}
    a0: {value: 3750.7022636859842, std: 0.6313770401941237, determined: true, unit: "1/s^2"}
    dc_gain: {value: 6.666970888110802, std: 0.0003898582383764769, determined: true, unit: "rad/s/V"}
    tau1: {value: 0.16560225799098868, std: 1.0632920694960237e-05, determined: true, unit: "s"}
    tau2: {value: 0.0016099824996375683, std: 2.719182544443907e-07, determined: true, unit: "s"}
  fit_percent:
    position: 99.99114267492425
    current: 99.87129175232029
  rms:
    position: 0.00041010698756737595
    current: 0.00246583982313113
  solver: {iterations: 1053, starts: 1, time_s: 5.687382643, termination: "CONVERGENCE", reduced_chi2: 0.9283697576037336}
