# PUMA 560, first three links (base, shoulder, elbow) from a URDF: Corke &
# Armstrong-Helouvry, "A search for consensus among model parameters reported for the PUMA 560
# robot", ICRA 1994, as the Robotics Toolbox for Python gives them (models/DH/Puma560.py).
# The toolbox's base offset d1 = 0.672 m is left out (it does not change the dynamics); joint ranges
# are the toolbox's qlim (+-160, +-110, +-135 deg).
# Published, not physical: link 1's inertia [0, 0.35, 0] is only semi-definite and link 3's
# breaks the triangle inequality (Iyy > Ixx + Izz); both load with a warning.
# Motors: Jm = 200e-6 kg m^2, viscous Bm and gear ratios |G| from the same model (the sign of G
# only sets the motor's direction). ASSUMED, not published with it: the electrical data. Kt = Ke
# = 0.228 (Corke's joint-2 motor, Robotics, Vision and Control), R = 2.1 ohm and L = 2 mH for
# every joint.
#   jointdyn arm configs/puma560_urdf.yaml --q 0,0.5,-1
# The same arm as configs/puma560.yaml, its links read from configs/puma560.urdf (the DH
# frames written as URDF joint origins; each inertial turned into the link frame by its rpy).
arm:
  name: puma560
  urdf: arm.urdf        # relative to this file
  base_link: base_link
  tip_link: link3
  gravity_m_s2: [0, 0, -9.81]
  joints:
    joint1: {motor_inertia_kg_m2: 200e-6, motor_damping_Nms_per_rad: 1.48e-3, gear_ratio: 62.6111,
             resistance_ohm: 2.1, inductance_H: 2e-3, torque_constant_Nm_per_A: 0.228, back_emf_V_s_per_rad: 0.228}
    joint2: {motor_inertia_kg_m2: 200e-6, motor_damping_Nms_per_rad: 0.817e-3, gear_ratio: 107.815,
             resistance_ohm: 2.1, inductance_H: 2e-3, torque_constant_Nm_per_A: 0.228, back_emf_V_s_per_rad: 0.228}
    joint3: {motor_inertia_kg_m2: 200e-6, motor_damping_Nms_per_rad: 1.38e-3, gear_ratio: 53.7063,
             resistance_ohm: 2.1, inductance_H: 2e-3, torque_constant_Nm_per_A: 0.228, back_emf_V_s_per_rad: 0.228}
--- arm.urdf
<?xml version="1.0"?>
<!-- PUMA 560, first three links: the standard DH table of configs/puma560.yaml written as URDF.
     Each link frame is DH frame i-1 turned by q_i about z; the fixed DH part Tz(d) Tx(a) Rx(alpha)
     of link i is joint i+1's origin, and link i's inertial (given in DH frame i) sits at that
     transform: xyz = Rx(alpha) r + (a, 0, d), rpy = (alpha, 0, 0), the inertia on its principal
     axes. Limits: the Robotics Toolbox's qlim. Source and caveats: configs/puma560.yaml. -->
<robot name="puma560">
  <link name="base_link"/>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.792526803190927" upper="2.792526803190927" effort="100" velocity="5"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" iyy="0.35" izz="0" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.9198621771937625" upper="1.9198621771937625" effort="100" velocity="5"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.068 0.006 0.2275" rpy="0 0 0"/>
      <mass value="17.4"/>
      <inertia ixx="0.13" iyy="0.524" izz="0.539" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.4318 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.356194490192345" upper="2.356194490192345" effort="100" velocity="5"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0 0.070 0.16415" rpy="-1.5707963267948966 0 0"/>
      <mass value="4.8"/>
      <inertia ixx="0.066" iyy="0.086" izz="0.0125" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
</robot>
