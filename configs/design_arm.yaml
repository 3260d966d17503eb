# Design of the paper's 3-DOF arm (configs/paper_arm.yaml repeated, plus a design: section):
# damping B and gear ratio n free, classic margins. Motor data from Table 2, link inertia from
# the arm geometry (worst-case pose), so the gear ratio matters: J = n Jm + Jl/n falls with n
# (inertia matching) while the back-EMF term n Ke Kt grows with n and lowers Kv.
#   jointdyn design configs/design_arm.yaml --plot map.svg
arm:
  pose: worst_case          # link inertia maximised over the joint ranges (nominal: at nominal_rad)
  payload_kg: 0.0
  links:
    upper: {mass_kg: 1.0, length_m: 1.0}     # m1, L1
    fore:  {mass_kg: 0.06, length_m: 0.9}    # m2, L2
  joints:
    base:
      motor_inertia_kg_m2: 0.001
      motor_damping_Nms_per_rad: 0.001
      resistance_ohm: 2.5
      inductance_H: 0.004
      torque_constant_Nm_per_A: 0.1
      back_emf_V_s_per_rad: 0.1
      gear_ratio: 1
      nominal_rad: 0.0
      range_rad: [-3.14159, 3.14159]
    shoulder:               # the paper's joint I
      motor_inertia_kg_m2: 0.001
      motor_damping_Nms_per_rad: 0.001
      resistance_ohm: 2.5
      inductance_H: 0.004
      torque_constant_Nm_per_A: 0.1
      back_emf_V_s_per_rad: 0.1
      gear_ratio: 1
      nominal_rad: 0.0
      range_rad: [-1.5708, 1.5708]
    elbow:                  # the paper's joint II
      motor_inertia_kg_m2: 0.0003
      motor_damping_Nms_per_rad: 0.01
      resistance_ohm: 3.5
      inductance_H: 0.001
      torque_constant_Nm_per_A: 0.05
      back_emf_V_s_per_rad: 0.05
      gear_ratio: 1
      nominal_rad: 0.0
      range_rad: [-2.5, 2.5]
design:
  vary:
    B: [1.0e-5, 10]         # total link-side damping [N m s/rad], log-spaced search
    n: [1, 200]             # gear ratio r_l / r_m (or list the ratios on offer under gear_ratios:)
  objective: peak:paper     # 20 log10 |G(j 1e-20)|, i.e. maximise Kv = Kt / (B R + n Ke Kt)
  preset: classic           # GM >= 6 dB, PM >= 45 deg, closed loop stable
  algorithm:
    global: isres           # GN_ISRES, seeded
    local: cobyla           # LN_COBYLA refine
    seed: 1
