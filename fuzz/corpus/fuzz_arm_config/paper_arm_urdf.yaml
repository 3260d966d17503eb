# The paper's 3-DOF articulated arm (Fig. 4) as rigid bodies: configs/paper_arm.yaml's rods as
# links with inertia tensors, read from configs/paper_arm.urdf (the twin of
# configs/paper_arm_dh.yaml). Each rod is thin and uniform: inertia [0, m L^2/12, m L^2/12]
# about its middle, the rod along x. upper: m1 = 1 kg, L1 = 1 m; fore: m2 = 0.06 kg, L2 = 0.9 m.
# base: yaw about the vertical; shoulder: the upper link's elevation; elbow: relative to it.
# Motor data from Table 2 as in configs/paper_arm.yaml (the paper gives no base motor: joint I's).
#   jointdyn arm configs/paper_arm_urdf.yaml --q 0,0.3,0.5
arm:
  name: paper_arm
  urdf: arm.urdf      # relative to this file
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
--- arm.urdf
<?xml version="1.0"?>
<!-- The paper's 3-DOF arm (Fig. 4) as URDF: configs/paper_arm_dh.yaml's standard DH table with
     each rod a thin uniform rod (inertia [0, m L^2/12, m L^2/12] about its middle, rod along x).
     base: yaw about the vertical; shoulder: the upper link's elevation; elbow: relative to it. -->
<robot name="paper_arm">
  <link name="base_link"/>
  <joint name="base" type="revolute">
    <parent link="base_link"/>
    <child link="turntable"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="10" velocity="5"/>
  </joint>
  <link name="turntable"/>
  <joint name="shoulder" type="revolute">
    <parent link="turntable"/>
    <child link="upper"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5708" upper="1.5708" effort="10" velocity="5"/>
  </joint>
  <link name="upper">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0" iyy="0.08333333333333333" izz="0.08333333333333333" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="upper"/>
    <child link="fore"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="10" velocity="5"/>
  </joint>
  <link name="fore">
    <inertial>
      <origin xyz="0.45 0 0" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="0" iyy="0.00405" izz="0.00405" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
</robot>
