# Truth of heavy_frf.csv, written by `jointdyn simulate` (a joint config: margins/fit compare)
joint:
  name: "heavy_joint"
  inertia_kg_m2: 0.05
  damping_Nms_per_rad: 0.5
  resistance_ohm: 1.2
  inductance_H: 0.01
  torque_constant_Nm_per_A: 0.5
  back_emf_V_s_per_rad: 0.5
  gear_ratio: 1
meta:
  data: "heavy_frf.csv"
  model_config: "datasets/heavy_joint.yaml"
  input: frf
  output: position
  f0_hz: 0.05
  f1_hz: 200
  points: 60
  noise_db: 0.1
  noise_phase_deg: 0.5
  seed: 51
