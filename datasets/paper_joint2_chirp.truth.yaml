# Truth of paper_joint2_chirp.csv, written by `jointdyn simulate` (a joint config: margins/fit compare)
joint:
  name: "II"
  inertia_kg_m2: 0.0003
  damping_Nms_per_rad: 0.01
  resistance_ohm: 3.5
  inductance_H: 0.001
  torque_constant_Nm_per_A: 0.05
  back_emf_V_s_per_rad: 0.05
  gear_ratio: 1
meta:
  data: "paper_joint2_chirp.csv"
  model_config: "configs/paper_joint2.yaml"
  input: chirp
  duration_s: 0.3
  dt_s: 5e-05
  amplitude_V: 6
  offset_V: 0
  channels: [position,current]
  noise_position_rad: 0.0001
  noise_velocity_rad_s: 0
  noise_current_A: 0.001
  quantize_counts_per_rev: 0
  chirp_f0_hz: 1
  chirp_f1_hz: 1000
  seed: 23
