# A heavy joint (large motor driving a heavy link directly): jointdyn datasets/ truth model.
joint:
  name: heavy_joint
  inertia_kg_m2: 0.05             # J
  damping_Nms_per_rad: 0.5        # B
  resistance_ohm: 1.2             # R
  inductance_H: 0.01              # L
  torque_constant_Nm_per_A: 0.5   # Kt
  back_emf_V_s_per_rad: 0.5       # Ke
  gear_ratio: 1
