joint: {name: a, inertia_kg_m2: 1e-3, resistance_ohm: 2, inductance_H: 1e-3, torque_constant_Nm_per_A: 0.1, back_emf_V_s_per_rad: 0.1}
analysis: {band_rad_s: [0.01, 1e5], output: velocity}
sweep: {param: B, values: "1 0.1 0.01"}
