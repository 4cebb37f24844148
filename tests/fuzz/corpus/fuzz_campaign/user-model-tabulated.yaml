campaign: user-model-tabulated
description: >
  A user tabulated model (docs/campaign.md, "User models"): short-period and pitch-attitude
  matrices at 20 and 40 m/s, interpolated in airspeed, under a user gain-scheduled PI + pitch-rate
  law (the structure of the QTW SCAS, seed 002) with its own gains. Stable and damped over the
  whole range; the step requirement holds only from about 21 to 28.5 m/s (the grid shows where).
seed: 3
model:
  tabulated:
    name: pitch-table
    schedule_parameter: V
    schedule_unit: m/s
    states: [alpha, q, theta]
    inputs: [de]
    points:
      - {name: V20, schedule: 20, A: [[-1, 1, 0], [-4, -2, 0], [0, 1, 0]], B: [[0], [-0.1], [0]]}
      - {name: V40, schedule: 40, A: [[-2, 1, 0], [-16, -4, 0], [0, 1, 0]], B: [[0], [-0.4], [0]]}
  point: V20
scas:
  pi_rate:
    name: user-pi
    effectors: [de]
    schedule_parameter: V
    breakpoints: [20, 40]
    gains:
      - {k_p: -20, k_i: -10, k_rate: [5]}
      - {k_p: -10, k_i: -5, k_rate: [2]}
parameters:
  - {name: V, range: [20, 40], nominal: 25}
criteria:
  - {name: stable, type: d_region, region: [{half_plane: {sigma: 0.0}}]}
  - {name: damped, type: d_region, region: [{sector: {zeta_min: 0.3}}]}
  - name: pitch_step
    type: step_response
    amplitude_rad: 0.05
    duration_s: 20
    overshoot_pct: 40
    settling_time_s: 15
stages:
  - {name: nominal, method: nominal}
  - {name: grid, method: grid, axes: [V], points: 41}
