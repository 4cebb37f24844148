campaign: mh1000-randomized
description: >
  Seed 000 (Lorefice, Pralio & Tempo 2009) end to end on the reconstructed MH1000 model:
  RGS (Algorithm 1) with flight speed and mass critical (4 vertices, log-over-log eps 4e-5,
  delta 3e-4: N_K = 202790), pole placement (Algorithm 2, Eq. 20), RSRA/RPRA (Algorithms 3-4,
  Chernoff eps = delta = 0.0145: N = 11717, natural log) for every candidate including the
  Table 4 gains, degradation curves for rho in [0, 1.5] with the aero data frozen (Eq. 21) and
  the Eq. 23-25 selection. Results: docs/results/mh1000.md.
seed: 2009
model: {builtin: mh1000}
scas: K4
parameters: all
criteria:
  - name: s_rgs
    type: modal
    short_period: {wn: [4, 6], zeta: [0.5, 0.9]}
    phugoid: {wn: [1, 1.5], zeta: [0.1, 0.3]}
  - name: s_rpra
    type: bandwidth
    bandwidth_rad_s: [2.5, 5]
    phase_delay_s: [0, 0.05]
stages:
  - name: randomized-design
    method: probabilistic
    workflow: mh1000
    epsilon: 0.0145
    delta: 0.0145
    rgs_epsilon: 4.0e-5
    rgs_delta: 3.0e-4
    rgs_candidates: 5
    keep_worst: 10
    degradation:
      parameters: [flight_speed_mps, altitude_m, mass_kg, wingspan_m, mean_aero_chord_m, wing_surface_m2, pitch_inertia_kgm2]
      frozen: [C_X, C_Z, C_m, C_Xq, C_Zq, C_mq, C_Xdelta, C_Zdelta, C_mdelta]
      rho: [0, 0.125, 0.25, 0.375, 0.5, 0.625, 0.75, 0.875, 1.0, 1.125, 1.25, 1.375, 1.5]
