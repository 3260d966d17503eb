# The issue-22 trial: PUMA 560 links 1-3 (configs/puma560.urdf, as configs/puma560_urdf.yaml) with a
# catalogue motor on every joint and a 48 V / 10 A amplifier.
# Motor, maxon RE 40 class (datasheet figures, 48 V winding): R = 1.16 ohm, L = 0.33 mH,
# Kt = Ke = 0.0603 N m/A, rotor inertia 142 g cm^2 = 1.42e-5 kg m^2, 3 A continuous (thermal),
# 12 000 rpm = 1256.6 rad/s maximum speed. ASSUMED: the viscous friction Bm = 5e-6 N m s/rad
# (about the datasheet's no-load current, 69 mA at 7580 rpm, as viscous), the gear ratios (the
# issue's trial leaves them to design; these are inside the ranges `jointdyn arm --gear-range`
# finds for a 1 rad / 1 s minimum-jerk move of each joint from the pose below) and the loop gains.
#   jointdyn arm configs/puma560_re40.yaml --simulate --move joint2=1:1 --duration 1.5 --sample-rate 1000
#   jointdyn arm configs/puma560_re40.yaml --gear-range --move joint1=1:1 --move joint2=1:1 --move joint3=1:1
arm:
  name: puma560_re40
  urdf: puma560.urdf
  base_link: base_link
  tip_link: link3
  gravity_m_s2: [0, 0, -9.81]
  joints:
    joint1: {motor_inertia_kg_m2: 1.42e-5, motor_damping_Nms_per_rad: 5e-6, gear_ratio: 120,
             resistance_ohm: 1.16, inductance_H: 0.33e-3, torque_constant_Nm_per_A: 0.0603, back_emf_V_s_per_rad: 0.0603,
             loop_gain_V_per_rad: 100,
             supply_voltage_V: 48, peak_current_A: 10, continuous_current_A: 3, max_motor_speed_rad_s: 1256.6}
    joint2: {motor_inertia_kg_m2: 1.42e-5, motor_damping_Nms_per_rad: 5e-6, gear_ratio: 300,
             resistance_ohm: 1.16, inductance_H: 0.33e-3, torque_constant_Nm_per_A: 0.0603, back_emf_V_s_per_rad: 0.0603,
             loop_gain_V_per_rad: 100,
             supply_voltage_V: 48, peak_current_A: 10, continuous_current_A: 3, max_motor_speed_rad_s: 1256.6}
    joint3: {motor_inertia_kg_m2: 1.42e-5, motor_damping_Nms_per_rad: 5e-6, gear_ratio: 120,
             resistance_ohm: 1.16, inductance_H: 0.33e-3, torque_constant_Nm_per_A: 0.0603, back_emf_V_s_per_rad: 0.0603,
             loop_gain_V_per_rad: 100,
             supply_voltage_V: 48, peak_current_A: 10, continuous_current_A: 3, max_motor_speed_rad_s: 1256.6}
