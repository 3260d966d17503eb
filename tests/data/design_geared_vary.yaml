# design fixture: tests/data/design_geared.yaml's joint with the free set named in its design: section
# (n and Kp), as `--vary n=1:100 --vary Kp=0.1:100` names it on the command line: the same design.
joint:
  name: geared
  motor_inertia_kg_m2: 0.001
  link_inertia_kg_m2: 0.4
  damping_Nms_per_rad: 0.002
  resistance_ohm: 2.5
  inductance_H: 0.004
  torque_constant_Nm_per_A: 0.1
  back_emf_V_s_per_rad: 0.1
  gear_ratio: 10
  loop_gain_V_per_rad: 5
design:
  vary:
    n: [1, 100]
    Kp: [0.1, 100]
  objective: crossover
