# The paper's 3-DOF articulated arm (Fig. 4): base yaw, shoulder and elbow, each driven by a
# DC motor through a gear. Motor data from Table 2 (its J taken as the rotor inertia Jm);
# link inertia about each joint from the arm geometry (uniform rods), so the gear ratio matters.
# The paper gives no motor for the base; it uses joint I's. Damping is the paper's choice.
arm:
  pose: worst_case          # link inertia maximised over the joint ranges (nominal: at nominal_rad)
  payload_kg: 0.0
  links:
    upper: {mass_kg: 1.0, length_m: 1.0}     # m1, L1
    fore:  {mass_kg: 0.06, length_m: 0.9}    # m2, L2
  joints:
    base:
      motor_inertia_kg_m2: 0.001
      motor_damping_Nms_per_rad: 0.001
      resistance_ohm: 2.5
      inductance_H: 0.004
      torque_constant_Nm_per_A: 0.1
      back_emf_V_s_per_rad: 0.1
      gear_ratio: 1
      nominal_rad: 0.0
      range_rad: [-3.14159, 3.14159]
    shoulder:               # the paper's joint I
      motor_inertia_kg_m2: 0.001
      motor_damping_Nms_per_rad: 0.001
      resistance_ohm: 2.5
      inductance_H: 0.004
      torque_constant_Nm_per_A: 0.1
      back_emf_V_s_per_rad: 0.1
      gear_ratio: 1
      nominal_rad: 0.0
      range_rad: [-1.5708, 1.5708]
    elbow:                  # the paper's joint II
      motor_inertia_kg_m2: 0.0003
      motor_damping_Nms_per_rad: 0.01
      resistance_ohm: 3.5
      inductance_H: 0.001
      torque_constant_Nm_per_A: 0.05
      back_emf_V_s_per_rad: 0.05
      gear_ratio: 1
      nominal_rad: 0.0
      range_rad: [-2.5, 2.5]
