campaign: qtw-demo
description: >
  QTW-UAV baseline SCAS (seed 002) across the transition: gridding and the polynomial
  D-stability map over wing tilt x pitching-moment derivative, and the mu robustness study
  (J_RS, J_NP, J_RP, S_WC) for the gain schedules baseline, A, B, C with weights WP0 and WP1.
seed: 2026
model: {builtin: qtw}
scas: baseline
parameters:
  - {name: tilt_deg, range: [0, 90], nominal: 15}
  - {name: M_w_scale, range: [0.0, 3.0], nominal: 1.0}
criteria:
  - name: stable
    type: d_region
    region: [{half_plane: {sigma: 0.0}}]
  - name: damped
    type: d_region
    region: [{half_plane: {sigma: 0.02}}, {sector: {zeta_min: 0.2}}]
  - name: pitch_step
    type: step_response
    amplitude_rad: 0.05
    duration_s: 40
    dt_s: 0.02
    overshoot_pct: 60
    settling_time_s: 30
stages:
  - {name: nominal, method: nominal}
  - {name: grid, method: grid, axes: [tilt_deg, M_w_scale], points: 65}
  - {name: map, method: polynomial, axes: [tilt_deg, M_w_scale], criterion: damped}
  - name: robustness
    method: mu
    study: qtw_robustness
    schedules: [baseline, A, B, C]
    weights: [WP0, WP1]
