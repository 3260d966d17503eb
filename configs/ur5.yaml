# Universal Robots UR5, 6 revolute joints, from the published URDF (Gepetto/example-robot-data,
# BSD-2-Clause; ../shared/data/arms/README.md gives its source and licence; it is not copied here).
# Joint ranges: the URDF's (+-2 pi, the elbow +-pi); the search uses one period of each.
# Motors: ASSUMED, illustrative only (not published with the URDF): a harmonic drive of 101:1 and a
# small servo motor per joint (Jm 0.4e-4 kg m^2 on the large joints, 0.1e-4 on the wrists).
#   jointdyn arm configs/ur5.yaml --workspace
#   jointdyn arm configs/ur5.yaml --q 0,-1.57,1.57,0,1.57,0 --qd 0.5,0,0,0,0,0
arm:
  name: ur5
  urdf: ../../shared/data/arms/ur5_robot.urdf   # relative to this file: the checkout's ../shared
  base_link: base_link
  tip_link: tool0
  gravity_m_s2: [0, 0, -9.81]
  joints:
    shoulder_pan_joint: {motor_inertia_kg_m2: 0.4e-4, motor_damping_Nms_per_rad: 1e-4, gear_ratio: 101,
             resistance_ohm: 0.6, inductance_H: 0.5e-3, torque_constant_Nm_per_A: 0.11, back_emf_V_s_per_rad: 0.11}
    shoulder_lift_joint: {motor_inertia_kg_m2: 0.4e-4, motor_damping_Nms_per_rad: 1e-4, gear_ratio: 101,
             resistance_ohm: 0.6, inductance_H: 0.5e-3, torque_constant_Nm_per_A: 0.11, back_emf_V_s_per_rad: 0.11}
    elbow_joint: {motor_inertia_kg_m2: 0.4e-4, motor_damping_Nms_per_rad: 1e-4, gear_ratio: 101,
             resistance_ohm: 0.6, inductance_H: 0.5e-3, torque_constant_Nm_per_A: 0.11, back_emf_V_s_per_rad: 0.11}
    wrist_1_joint: {motor_inertia_kg_m2: 0.1e-4, motor_damping_Nms_per_rad: 1e-4, gear_ratio: 101,
             resistance_ohm: 0.6, inductance_H: 0.5e-3, torque_constant_Nm_per_A: 0.11, back_emf_V_s_per_rad: 0.11}
    wrist_2_joint: {motor_inertia_kg_m2: 0.1e-4, motor_damping_Nms_per_rad: 1e-4, gear_ratio: 101,
             resistance_ohm: 0.6, inductance_H: 0.5e-3, torque_constant_Nm_per_A: 0.11, back_emf_V_s_per_rad: 0.11}
    wrist_3_joint: {motor_inertia_kg_m2: 0.1e-4, motor_damping_Nms_per_rad: 1e-4, gear_ratio: 101,
             resistance_ohm: 0.6, inductance_H: 0.5e-3, torque_constant_Nm_per_A: 0.11, back_emf_V_s_per_rad: 0.11}
