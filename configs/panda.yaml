# Franka Emika Panda, 7 revolute joints (panda_link0 -> panda_link7, the hand left off), from the
# published URDF (Gepetto/example-robot-data, BSD-2-Clause; ../shared/data/arms/README.md gives its
# source and licence; it is not copied here). Joint ranges: the URDF's.
# Motors: ASSUMED, illustrative only (not published with the URDF): a 100:1 drive and a small
# servo motor per joint (Jm 0.4e-4 kg m^2 on joints 1-4, 0.1e-4 on 5-7).
#   jointdyn arm configs/panda.yaml --workspace
#   jointdyn arm configs/panda.yaml --q 0,0,0,-1.57,0,1.57,0.78
arm:
  name: panda
  urdf: ../../shared/data/arms/panda.urdf   # relative to this file: the checkout's ../shared
  base_link: panda_link0
  tip_link: panda_link7
  gravity_m_s2: [0, 0, -9.81]
  joints:
    panda_joint1: {motor_inertia_kg_m2: 0.4e-4, motor_damping_Nms_per_rad: 1e-4, gear_ratio: 100,
             resistance_ohm: 0.6, inductance_H: 0.5e-3, torque_constant_Nm_per_A: 0.11, back_emf_V_s_per_rad: 0.11}
    panda_joint2: {motor_inertia_kg_m2: 0.4e-4, motor_damping_Nms_per_rad: 1e-4, gear_ratio: 100,
             resistance_ohm: 0.6, inductance_H: 0.5e-3, torque_constant_Nm_per_A: 0.11, back_emf_V_s_per_rad: 0.11}
    panda_joint3: {motor_inertia_kg_m2: 0.4e-4, motor_damping_Nms_per_rad: 1e-4, gear_ratio: 100,
             resistance_ohm: 0.6, inductance_H: 0.5e-3, torque_constant_Nm_per_A: 0.11, back_emf_V_s_per_rad: 0.11}
    panda_joint4: {motor_inertia_kg_m2: 0.4e-4, motor_damping_Nms_per_rad: 1e-4, gear_ratio: 100,
             resistance_ohm: 0.6, inductance_H: 0.5e-3, torque_constant_Nm_per_A: 0.11, back_emf_V_s_per_rad: 0.11}
    panda_joint5: {motor_inertia_kg_m2: 0.1e-4, motor_damping_Nms_per_rad: 1e-4, gear_ratio: 100,
             resistance_ohm: 0.6, inductance_H: 0.5e-3, torque_constant_Nm_per_A: 0.11, back_emf_V_s_per_rad: 0.11}
    panda_joint6: {motor_inertia_kg_m2: 0.1e-4, motor_damping_Nms_per_rad: 1e-4, gear_ratio: 100,
             resistance_ohm: 0.6, inductance_H: 0.5e-3, torque_constant_Nm_per_A: 0.11, back_emf_V_s_per_rad: 0.11}
    panda_joint7: {motor_inertia_kg_m2: 0.1e-4, motor_damping_Nms_per_rad: 1e-4, gear_ratio: 100,
             resistance_ohm: 0.6, inductance_H: 0.5e-3, torque_constant_Nm_per_A: 0.11, back_emf_V_s_per_rad: 0.11}
