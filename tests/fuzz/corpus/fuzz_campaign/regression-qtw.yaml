campaign: regression-qtw
description: >
  Fast clearance regression campaign for CI (tests/regression/, docs/ci.md): the QTW-UAV baseline
  SCAS over wing tilt x pitching-moment derivative, gridded and mapped with the polynomial method,
  plus the mu robustness study of the law under clearance. Runs in seconds; its baseline results are
  committed as tests/regression/qtw.sqlite.
seed: 7
model: {builtin: qtw}
scas: baseline
parameters:
  - {name: tilt_deg, range: [0, 90], nominal: 15}
  - {name: M_w_scale, range: [0.1, 3.0], nominal: 1.0}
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
    duration_s: 30
    dt_s: 0.05
    overshoot_pct: 60
    settling_time_s: 25
stages:
  - {name: nominal, method: nominal}
  - {name: grid, method: grid, axes: [tilt_deg, M_w_scale], points: 17}
  - {name: map, method: polynomial, axes: [tilt_deg, M_w_scale], criterion: damped}
  - name: robustness
    method: mu
    study: qtw_robustness
    weights: [WP0]   # schedules: the campaign's scas
    frequencies: 60
  - name: hil
    method: hil
    points: named
    named: [{tilt_deg: 0}, {tilt_deg: 15}, {tilt_deg: 5.625, M_w_scale: 2.5}, {tilt_deg: 11.25, M_w_scale: 0.4625}]
rig:
  plant_rate_hz: 100
  start_s: 0.5
  noise_seed: 7
  sensors:
    theta: {noise_std: 0.0005}
