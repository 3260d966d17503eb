# Joint I of the paper (Table 2), as printed: total link-side J and B given directly,
# r_m = r_l (gear ratio 1). B is the value the paper chose; the sweep lists Table 3's values.
joint:
  name: I
  inertia_kg_m2: 0.001            # J
  damping_Nms_per_rad: 0.001      # B (the paper's choice for joint I)
  resistance_ohm: 2.5             # R
  inductance_H: 0.004             # L
  torque_constant_Nm_per_A: 0.1   # Kt ("km" in Table 2)
  back_emf_V_s_per_rad: 0.1       # Ke
  gear_ratio: 1                   # n = r_l / r_m
analysis:
  peak_definition: paper          # 20 log10 |G(jw)| at w = 1e-20 rad/s, as the paper's Tables 3-4
sweep:
  param: B
  values: [10, 0.1, 0.01, 0.001, 0.00001]   # Table 3
