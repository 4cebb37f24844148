campaign: regression-mh1000
description: >
  Fast clearance regression campaign for CI (tests/regression/, docs/ci.md): the MH1000 mini-UAV
  with the Table 4 gain K4 (seed 000) over all 16 uncertain parameters: a speed x mass grid, the
  polynomial D-stability map on the same axes, a small RSRA/RPRA Monte Carlo (Chernoff
  eps = delta = 0.05: N = 738) and the parametric mu study (seed 004). Runs in seconds; its
  baseline results are committed as tests/regression/mh1000.sqlite.
seed: 2009
model: {builtin: mh1000}
scas: K4
parameters: all
criteria:
  - name: stable
    type: d_region
    region: [{half_plane: {sigma: 0.0}}]
  - name: s_rgs
    type: modal
    short_period: {wn: [4, 6], zeta: [0.5, 0.9]}
    phugoid: {wn: [1, 1.5], zeta: [0.1, 0.3]}
stages:
  - {name: nominal, method: nominal}
  - {name: grid, method: grid, axes: [flight_speed_mps, mass_kg], points: 13}
  - name: map
    method: polynomial
    axes: [flight_speed_mps, mass_kg]
    region: [{half_plane: {sigma: 0.1}}, {sector: {zeta_min: 0.1}}]
  - {name: monte-carlo, method: probabilistic, epsilon: 0.05, delta: 0.05}
  - {name: parametric-mu, method: mu, study: parametric, frequencies: 40}
