# The paper's 3-DOF articulated arm (Fig. 4) as rigid bodies: configs/paper_arm.yaml's rods as
# links with inertia tensors, in a standard DH table. Each rod is thin and uniform, along x of its
# DH frame (which sits at the rod's distal end): centre of mass at -L/2, inertia
# [0, m L^2/12, m L^2/12] about it. upper: m1 = 1 kg, L1 = 1 m; fore: m2 = 0.06 kg, L2 = 0.9 m.
# base: yaw about the vertical; shoulder: the upper link's elevation; elbow: relative to it.
# Motor data from Table 2 as in configs/paper_arm.yaml (the paper gives no base motor: joint I's).
#   jointdyn arm configs/paper_arm_dh.yaml --q 0,0.3,0.5 --format json
#   jointdyn arm configs/paper_arm_dh.yaml --workspace
# configs/paper_arm_urdf.yaml is the same arm from configs/paper_arm.urdf.
arm:
  name: paper_arm
  dh:
    convention: standard
    links:
      - {joint: base, link: turntable, alpha_rad: 1.5707963267948966, range_rad: [-3.14159, 3.14159],
         mass_kg: 0, inertia_kg_m2: [0, 0, 0]}
      - {joint: shoulder, link: upper, a_m: 1.0, range_rad: [-1.5708, 1.5708],
         mass_kg: 1.0, com_m: [-0.5, 0, 0], inertia_kg_m2: [0, 0.08333333333333333, 0.08333333333333333]}
      - {joint: elbow, link: fore, a_m: 0.9, range_rad: [-2.5, 2.5],
         mass_kg: 0.06, com_m: [-0.45, 0, 0], inertia_kg_m2: [0, 0.00405, 0.00405]}
  gravity_m_s2: [0, 0, -9.81]
  joints:
    base: {motor_inertia_kg_m2: 0.001, motor_damping_Nms_per_rad: 0.001, gear_ratio: 1,
           resistance_ohm: 2.5, inductance_H: 0.004, torque_constant_Nm_per_A: 0.1, back_emf_V_s_per_rad: 0.1}
    shoulder: {motor_inertia_kg_m2: 0.001, motor_damping_Nms_per_rad: 0.001, gear_ratio: 1,      # joint I
               resistance_ohm: 2.5, inductance_H: 0.004, torque_constant_Nm_per_A: 0.1, back_emf_V_s_per_rad: 0.1}
    elbow: {motor_inertia_kg_m2: 0.0003, motor_damping_Nms_per_rad: 0.01, gear_ratio: 1,         # joint II
            resistance_ohm: 3.5, inductance_H: 0.001, torque_constant_Nm_per_A: 0.05, back_emf_V_s_per_rad: 0.05}
