# jointdyn fit result (IDIM-LS): configs/emps.yaml on ../shared/data/real/emps/emps_train.csv
# Validate on another record: jointdyn validate THIS_FILE --data OTHER.csv
experiment:
  name: "EMPS"
  input: force
  joint_type: prismatic
  drive_gain: 35.15065188248547
  position_unit: m
  time_unit: s
  columns:
    time: "t_s"
    position: "qm_m"
    input: "vir_V"
    reference: "qg_m"
  friction:
    viscous: true
    coulomb: true
    offset: true
    asymmetric: false
  filter:
    order: 4
    cutoff_Hz: 100
  decimation: 10
  edge_samples: 50
  controller:
    kp_1_s: 160.18
    kv: 243.45
    saturation: 10
    added_input_column: "pulses_N"
fit:
  method: IDIM-LS
  model: mechanical
  source_config: "configs/emps.yaml"
  fitted_on: "../shared/data/real/emps/emps_train.csv"
  relative_error_pct: 4.03905545134589
  condition_number: 26.006464257908856
  not_identifiable: [R, L, Ke]   # a force-driven record carries no electrical information
  params:
    J: {value: 95.1162617268058, std: 0.10744132321087078, unit: "kg"}
    B: {value: 203.3730151372701, std: 1.1360791876299035, unit: "N s/m"}
    Fc: {value: 20.40899618682488, std: 0.10042781191607335, unit: "N"}
    offset: {value: -3.1700256141578476, std: 0.043990122448590505, unit: "N"}
