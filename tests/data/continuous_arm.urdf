<?xml version="1.0"?>
<!-- tests/data/continuous_arm.urdf: configs/paper_arm.urdf with the base and the shoulder
     continuous (no limits), the elbow revolute in [-2.5, 2.5]. From there on as configs/paper_arm.urdf:
     The paper's 3-DOF arm (Fig. 4) as URDF: configs/paper_arm_dh.yaml's standard DH table with
     each rod a thin uniform rod (inertia [0, m L^2/12, m L^2/12] about its middle, rod along x).
     base: yaw about the vertical; shoulder: the upper link's elevation; elbow: relative to it. -->
<robot name="paper_arm">
  <link name="base_link"/>
  <joint name="base" type="continuous">
    <parent link="base_link"/>
    <child link="turntable"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="turntable"/>
  <joint name="shoulder" type="continuous">
    <parent link="turntable"/>
    <child link="upper"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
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
