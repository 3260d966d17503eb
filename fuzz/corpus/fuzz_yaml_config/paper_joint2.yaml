# Joint II of the paper (Table 2), as printed; gear ratio 1. B is the paper's choice for joint II.
joint:
  name: II
  inertia_kg_m2: 0.0003           # J
  damping_Nms_per_rad: 0.01       # B (the paper's choice for joint II)
  resistance_ohm: 3.5             # R
  inductance_H: 0.001             # L
  torque_constant_Nm_per_A: 0.05  # Kt
  back_emf_V_s_per_rad: 0.05      # Ke
  gear_ratio: 1
analysis:
  peak_definition: paper
sweep:
  param: B
  values: [10, 0.1, 0.01, 0.001, 0.00001]   # Table 4
