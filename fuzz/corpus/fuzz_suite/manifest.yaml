defaults: {tolerance_rel: 0.05, drift_sigma: 5}
datasets:
  - {id: prbs, data: prbs.csv, truth: prbs.truth.yaml, config: prbs.yaml}
  - {id: pair, data: [prbs.csv, b.csv], tolerance_rel: 0.02}
--- prbs.csv
time_s,voltage_V,position_rad,current_A
0,0,-8.243580789e-05,0.009011911479
0.001,0,0.0001801251403,-0.003324926431
0.002,0,8.114370531e-05,-0.007930294761
0.003,0,-7.704701919e-05,0.007243765344
--- b.csv
time_s,voltage_V,position_rad,current_A
0,0,-8.243580789e-05,0.009011911479
0.001,0,0.0001801251403,-0.003324926431
--- prbs.truth.yaml
joint:
  name: "heavy_joint"
  inertia_kg_m2: 0.05
  damping_Nms_per_rad: 0.5
  resistance_ohm: 1.2
  inductance_H: 0.01
  torque_constant_Nm_per_A: 0.5
  back_emf_V_s_per_rad: 0.5
  gear_ratio: 1
  back_emf_convention: physical
meta:
  data: "delayed_prbs.csv"
  model_config: "datasets/heavy_joint.yaml"
  input: prbs
  duration_s: 2
  dt_s: 0.001
  amplitude_V: 24
  offset_V: 0
  channels: [position,current]
  noise_position_rad: 0.0001
  noise_velocity_rad_s: 0
  noise_current_A: 0.01
  quantize_counts_per_rev: 0
  rest_s: 0.2
  input_delay_samples: 2
  prbs_bit_s: 0.02
  prbs_order: 10
  seed: 62
bench: {tolerance_rel: 0.05, check: [J, B, Kt]}
--- prbs.yaml
data:
  files: [delayed_prbs.csv]
identify:
  max_input_delay_samples: 4
