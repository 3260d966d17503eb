# The trial of issue 22 with a PID controller on every joint (arm.controller: pid): configs/puma560_re40.yaml's
# PUMA 560 links 1-3, maxon RE 40 class motors and 48 V / 10 A amplifiers; the gains here are only the design's
# start (design --vary Kp/Kd/Ki/n sets them). README 'Drives, motion tasks and gear ratios' designs and certifies it:
#   jointdyn design configs/puma560_re40_pid.yaml --vary n=1:500 --vary Kp=10:1000 --vary Kd=0.01:10 --vary Ki=1:1000 \
#     --objective crossover --rate 1000 --move joint1=1:1 --move joint2=1:1 --move joint3=1:1 --feedforward gravity+task
arm:
  name: puma560_re40
  urdf: puma560.urdf
  base_link: base_link
  tip_link: link3
  gravity_m_s2: [0, 0, -9.81]
  controller: pid
  joints:
    joint1: {motor_inertia_kg_m2: 1.42e-5, motor_damping_Nms_per_rad: 5e-6, gear_ratio: 120,
             resistance_ohm: 1.16, inductance_H: 0.33e-3, torque_constant_Nm_per_A: 0.0603, back_emf_V_s_per_rad: 0.0603,
             loop_gain_V_per_rad: 100, derivative_gain_V_s_per_rad: 1, integral_gain_V_per_rad_s: 100, derivative_filter_s: 0.002,
             supply_voltage_V: 48, peak_current_A: 10, continuous_current_A: 3, max_motor_speed_rad_s: 1256.6}
    joint2: {motor_inertia_kg_m2: 1.42e-5, motor_damping_Nms_per_rad: 5e-6, gear_ratio: 300,
             resistance_ohm: 1.16, inductance_H: 0.33e-3, torque_constant_Nm_per_A: 0.0603, back_emf_V_s_per_rad: 0.0603,
             loop_gain_V_per_rad: 100, derivative_gain_V_s_per_rad: 1, integral_gain_V_per_rad_s: 100, derivative_filter_s: 0.002,
             supply_voltage_V: 48, peak_current_A: 10, continuous_current_A: 3, max_motor_speed_rad_s: 1256.6}
    joint3: {motor_inertia_kg_m2: 1.42e-5, motor_damping_Nms_per_rad: 5e-6, gear_ratio: 120,
             resistance_ohm: 1.16, inductance_H: 0.33e-3, torque_constant_Nm_per_A: 0.0603, back_emf_V_s_per_rad: 0.0603,
             loop_gain_V_per_rad: 100, derivative_gain_V_s_per_rad: 1, integral_gain_V_per_rad_s: 100, derivative_filter_s: 0.002,
             supply_voltage_V: 48, peak_current_A: 10, continuous_current_A: 3, max_motor_speed_rad_s: 1256.6}
