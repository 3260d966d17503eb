# tests/data/continuous_arm.yaml: the paper arm (configs/paper_arm_urdf.yaml) with a continuous base
# and shoulder (tests/data/continuous_arm.urdf): no range, searched over one period.
arm:
  name: paper_arm
  urdf: continuous_arm.urdf
  base_link: base_link
  tip_link: fore
  gravity_m_s2: [0, 0, -9.81]
  joints:
    base: {motor_inertia_kg_m2: 0.001, motor_damping_Nms_per_rad: 0.001, gear_ratio: 1,
           resistance_ohm: 2.5, inductance_H: 0.004, torque_constant_Nm_per_A: 0.1, back_emf_V_s_per_rad: 0.1}
    shoulder: {motor_inertia_kg_m2: 0.001, motor_damping_Nms_per_rad: 0.001, gear_ratio: 1,      # joint I
               resistance_ohm: 2.5, inductance_H: 0.004, torque_constant_Nm_per_A: 0.1, back_emf_V_s_per_rad: 0.1}
    elbow: {motor_inertia_kg_m2: 0.0003, motor_damping_Nms_per_rad: 0.01, gear_ratio: 1,         # joint II
            resistance_ohm: 3.5, inductance_H: 0.001, torque_constant_Nm_per_A: 0.05, back_emf_V_s_per_rad: 0.05}
