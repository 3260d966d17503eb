# design fixture: joint I of the paper with a damping box in which PM >= 45 deg cannot be met
# (PM rises with B; the PM = 45 deg edge is at B = 1.37e-3 N m s/rad).
joint:
  name: I
  inertia_kg_m2: 0.001
  damping_Nms_per_rad: 0.001
  resistance_ohm: 2.5
  inductance_H: 0.004
  torque_constant_Nm_per_A: 0.1
  back_emf_V_s_per_rad: 0.1
design:
  vary:
    B: [1.0e-5, 1.0e-4]
  preset: classic
