campaign: qtw-results
description: >
  Seed 002 robustness workflow reproduced for docs/results/qtw.md: J_RS, J_NP, J_RP (eqs. 59-61)
  with the fitted W_U and with the exact relative error l(w), at the six design points of seed 002
  Table 3, for the gain schedules baseline, A, B, C and the performance weights WP0, WP1.
  Model only (no rig, no DDS); regenerate with docs/results/make-qtw-results.sh.
seed: 2
model: {builtin: qtw}
scas: baseline
parameters:
  - {name: tilt_deg, range: [0, 90], nominal: 15}
criteria:   # required by every campaign; the mu stage does not use it
  - {name: stable, type: d_region, region: [{half_plane: {sigma: 0.0}}]}
stages:
  - name: robustness
    method: mu
    study: qtw_robustness
    schedules: [baseline, A, B, C]
    weights: [WP0, WP1]
