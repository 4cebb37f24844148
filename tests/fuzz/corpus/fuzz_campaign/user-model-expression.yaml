campaign: user-model-expression
description: >
  A user expression model (docs/campaign.md, "User models"): a pitch-attitude loop with an
  integrator and two first-order lags whose corner frequencies a and b (rad/s) are uncertain,
  closed by a proportional user law u = -K theta + v. The closed loop has the characteristic
  polynomial s^3 + (a+b) s^2 + a b s + K, so by Routh-Hurwitz it is stable exactly where
  a b (a + b) > K, and its gain margin is a b (a + b) / K.
seed: 7
model:
  expression:
    name: lag-lag-integrator
    description: theta/u = 1 / (s (s + a) (s + b))
    parameters:
      - {name: a, unit: rad/s, nominal: 2.5, range: [0.4, 3.0], valid: [0, 100], description: first lag corner}
      - {name: b, unit: rad/s, nominal: 2.5, range: [0.4, 3.0], valid: [0, 100], description: second lag corner}
    states: [theta, q, q_dot]
    inputs: [u]
    A: [[0, 1, 0], [0, 0, 1], [0, "-a * b", "-(a + b)"]]
    B: [[0], [0], [1]]
scas:
  static_feedback:
    name: P
    description: proportional attitude feedback, K = 6
    measured_outputs: [theta]
    controlled_inputs: [u]
    gain: [[6]]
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
