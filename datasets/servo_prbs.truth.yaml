# Truth of servo_prbs.csv, written by `jointdyn simulate` (a joint config: margins/fit compare)
joint:
  name: "small_servo"
  inertia_kg_m2: 2e-06
  damping_Nms_per_rad: 1e-06
  resistance_ohm: 8
  inductance_H: 0.0015
  torque_constant_Nm_per_A: 0.01
  back_emf_V_s_per_rad: 0.01
  gear_ratio: 1
meta:
  data: "servo_prbs.csv"
  model_config: "datasets/small_servo.yaml"
  input: prbs
  duration_s: 0.6
  dt_s: 0.0001
  amplitude_V: 6
  offset_V: 0
  channels: [position,current]
  noise_position_rad: 0.0002
  noise_velocity_rad_s: 0
  noise_current_A: 0.0002
  quantize_counts_per_rev: 0
  prbs_bit_s: 0.005
  prbs_order: 10
  seed: 32
