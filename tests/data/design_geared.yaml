# design fixture: a geared joint (rotor + link inertia, J = n Jm + Jl/n, the total damping B given),
# no design: section; tests/data/design_geared_vary.yaml is the same joint with n and Kp named there.
joint:
  name: geared
  motor_inertia_kg_m2: 0.001
  link_inertia_kg_m2: 0.4
  damping_Nms_per_rad: 0.002
  resistance_ohm: 2.5
  inductance_H: 0.004
  torque_constant_Nm_per_A: 0.1
  back_emf_V_s_per_rad: 0.1
  gear_ratio: 10
  loop_gain_V_per_rad: 5
