experiment:
  input: current
  drive_gain: 0.05
  columns: {time: t_s, position: q_deg, input: i_A}
  position_unit: deg
  friction: {asymmetric: true, offset: false}
