campaign: mh1000-demo
description: >
  MH1000 mini-UAV with the Table 4 gain K4 (seed 000): S_RGS modal and S_RPRA bandwidth criteria,
  a speed x mass grid, polynomial D-stability maps (speed x mass, speed x pitch inertia), RSRA/RPRA
  over all 16 uncertain parameters with a degradation curve, and the parametric mu study (seed 004).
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
  - name: s_rpra
    type: bandwidth
    bandwidth_rad_s: [2.5, 5]
    phase_delay_s: [0, 0.05]
stages:
  - {name: nominal, method: nominal}
  - {name: grid, method: grid, axes: [flight_speed_mps, mass_kg], points: 21}
  # Decay rate of at least 0.2 1/s (phugoid half-amplitude time <= 3.5 s) and zeta > 0.1: the
  # phugoid real part runs from about -0.13 (slow, heavy / high inertia) to -0.30 (fast, light),
  # so both maps show a boundary across the box (with sigma 0.1 each map was one cleared box).
  - name: map-speed-mass
    method: polynomial
    axes: [flight_speed_mps, mass_kg]
    region: [{half_plane: {sigma: 0.2}}, {sector: {zeta_min: 0.1}}]
  - name: map-speed-inertia
    method: polynomial
    axes: [flight_speed_mps, pitch_inertia_kgm2]
    region: [{half_plane: {sigma: 0.2}}, {sector: {zeta_min: 0.1}}]
  - name: monte-carlo
    method: probabilistic
    samples: 1000
    degradation:
      parameters: [flight_speed_mps, altitude_m, mass_kg, wingspan_m, mean_aero_chord_m, wing_surface_m2, pitch_inertia_kgm2]
      frozen: [C_X, C_Z, C_m, C_Xq, C_Zq, C_mq, C_Xdelta, C_Zdelta, C_mdelta]
      rho: [0, 0.75, 1.5]
  - name: parametric-mu
    method: mu
    study: parametric
    parameters: [C_Zq, C_mq, C_Zdelta, C_mdelta]
    free: [C_mq, C_mdelta]
    frequencies: 60
