# design fixture: 'Bx' is not a design variable (did you mean 'B'?)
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
    Bx: [1.0e-5, 10]
