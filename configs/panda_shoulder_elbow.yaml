# Franka Emika Panda (the published URDF, as configs/panda.yaml) with motors on the shoulder
# (panda_joint2) and the elbow (panda_joint4) only: the other five joints have no motor data, so
# their gearboxes hold them still, at arm.hold_rad (here the Panda's ready pose) or at 0. Every
# command works on the two motorised joints with the held ones locked, and says which are held and
# the torque that holds each.
# Motors: ASSUMED, illustrative only (as in configs/panda.yaml).
#   jointdyn arm configs/panda_shoulder_elbow.yaml --workspace
#   jointdyn arm configs/panda_shoulder_elbow.yaml --simulate --step panda_joint4=-1.2 --q 0,-1.57 --loop-gain 100
#   jointdyn design configs/panda_shoulder_elbow.yaml --robust workspace
arm:
  name: panda_shoulder_elbow
  urdf: ../../shared/data/arms/panda.urdf   # relative to this file: the checkout's ../shared
  base_link: panda_link0
  tip_link: panda_link7
  gravity_m_s2: [0, 0, -9.81]
  hold_rad: {panda_joint6: 1.57, panda_joint7: 0.78}   # joints 1, 3 and 5 at 0
  joints:
    panda_joint2: {motor_inertia_kg_m2: 0.4e-4, motor_damping_Nms_per_rad: 1e-4, gear_ratio: 100,
             resistance_ohm: 0.6, inductance_H: 0.5e-3, torque_constant_Nm_per_A: 0.11, back_emf_V_s_per_rad: 0.11}
    panda_joint4: {motor_inertia_kg_m2: 0.4e-4, motor_damping_Nms_per_rad: 1e-4, gear_ratio: 100,
             resistance_ohm: 0.6, inductance_H: 0.5e-3, torque_constant_Nm_per_A: 0.11, back_emf_V_s_per_rad: 0.11}
