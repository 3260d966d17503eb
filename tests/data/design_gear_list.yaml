# design fixture: a geared joint (rotor + link inertia, J = n Jm + Jl/n) with the gear ratios on
# offer listed; B searched in [1e-5, 1], classic margins, every key of the design: section given.
joint:
  name: geared
  motor_inertia_kg_m2: 0.001
  link_inertia_kg_m2: 0.4
  damping_Nms_per_rad: 0.001
  resistance_ohm: 2.5
  inductance_H: 0.004
  torque_constant_Nm_per_A: 0.1
  back_emf_V_s_per_rad: 0.1
  gear_ratio: 1
design:
  vary:
    B: [1.0e-5, 1]
  gear_ratios: [5, 10, 20, 50]
  objective: peak:paper
  preset: classic
  constraints:
    min_gm_dB: 10
    min_pm_deg: 50
    closed_loop_stable: true
  algorithm:
    global: direct
    local: cobyla
    seed: 3
    global_max_evals: 60
    local_max_evals: 80
    xtol_log10: 1.0e-11
  verify_grid: 0
