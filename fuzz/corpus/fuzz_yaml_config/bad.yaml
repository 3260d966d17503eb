joint:
  inertia_kg_m2: [1, 2]
  resistence_ohm: 1
