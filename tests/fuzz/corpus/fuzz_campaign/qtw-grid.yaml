campaign: qtw-grid
description: QTW baseline SCAS over wing tilt and the pitching-moment derivative M_w (gridding baseline)
seed: 1
model: {builtin: qtw}
scas: baseline
parameters:
  - {name: tilt_deg, range: [0, 90], nominal: 15}
  - {name: M_w_scale, range: [0.0, 3.0], nominal: 1.0}
criteria:
  - {name: stable, type: d_region, region: [{half_plane: {sigma: 0.0}}]}
  - {name: damped, type: d_region, region: [{sector: {zeta_min: 0.3}}]}
stages:
  - {name: nominal, method: nominal}
  - {name: grid, method: grid, axes: [tilt_deg, M_w_scale], points: 33}
