# A small hobby servo motor (rotor + light horn, no gear reflected): jointdyn datasets/ truth model.
joint:
  name: small_servo
  inertia_kg_m2: 2.0e-6           # J
  damping_Nms_per_rad: 1.0e-6     # B
  resistance_ohm: 8.0             # R
  inductance_H: 0.0015            # L
  torque_constant_Nm_per_A: 0.01  # Kt
  back_emf_V_s_per_rad: 0.01      # Ke
  gear_ratio: 1
