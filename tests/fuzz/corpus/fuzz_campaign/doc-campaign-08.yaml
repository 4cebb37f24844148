campaign: user-model-expression
seed: 7
model:
  expression:
    name: lag-lag-integrator
    parameters:
      - {name: a, unit: rad/s, nominal: 2.0, range: [0.4, 3.0], valid: [0, 100]}
      - {name: b, unit: rad/s, nominal: 1.5, range: [0.4, 3.0], valid: [0, 100]}
    states: [theta, q, q_dot]
    inputs: [u]
    A: [[0, 1, 0], [0, 0, 1], [0, "-a * b", "-(a + b)"]]
    B: [[0], [0], [1]]
scas:
  static_feedback: {name: P, measured_outputs: [theta], controlled_inputs: [u], gain: [[6]]}
parameters: all
criteria:
  - {name: stable, type: d_region, region: [{half_plane: {sigma: 0.0}}]}
  - {name: fast, type: d_region, region: [{half_plane: {sigma: 0.2}}]}
  - {name: margins, type: margins, gain_margin_db: 3, phase_margin_deg: 20}
stages:
  - {name: nominal, method: nominal}
  - {name: grid, method: grid, axes: [a, b], points: 27}
  - {name: map, method: polynomial, axes: [a, b], criterion: stable}
  - {name: monte-carlo, method: probabilistic, samples: 500}
