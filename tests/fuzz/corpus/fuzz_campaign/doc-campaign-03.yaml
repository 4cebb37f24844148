model:
  tabulated:                  # operating-point matrices, piecewise-linear in one schedule parameter
    name: my_table
    schedule_parameter: V     # the model's single parameter, uniform over the table's range
    schedule_unit: m/s
    states: [alpha, q, theta]
    inputs: [de]
    # outputs: [...]          # then every point needs C (outputs x states)
    points:                   # strictly increasing schedule; each point: name, schedule, A, B, C?, D?
      - {name: V20, schedule: 20, A: [[-1, 1, 0], [-4, -2, 0], [0, 1, 0]], B: [[0], [-0.1], [0]]}
      - {name: V40, schedule: 40, A: [[-2, 1, 0], [-16, -4, 0], [0, 1, 0]], B: [[0], [-0.4], [0]]}
  point: V20                  # optional: base the nominal on a named point
