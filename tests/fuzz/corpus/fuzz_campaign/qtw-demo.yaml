campaign: qtw-demo
description: >
  QTW-UAV baseline SCAS (seed 002) across the transition: gridding and the polynomial
  D-stability map over wing tilt x pitching-moment derivative, and the mu robustness study
  (J_RS, J_NP, J_RP, S_WC) for the gain schedules baseline, A, B, C with weights WP0 and WP1;
  then the grid's worst cases and three transition points flown on the DDS rig (rig-plant +
  rig-scas, lockstep at 200 Hz, sensor noise, an elevator rate limit) and judged on the pitch step;
  the transition points also fly a pitch doublet and a frequency sweep (docs/hil.md).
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
    overshoot_pct: 70       # the baseline law overshoots ~64 % at tilt 15 (a demo requirement, not the seed's)
    settling_time_s: 30
  - name: pitch_doublet     # judged on the hil doublets only
    type: doublet_response
    return_band_pct: 10
    return_time_s: 8
    peak_pct: 150
  - name: pitch_sweep       # judged on the hil sweeps only: rig vs linear model, and the resonance peak
    type: frequency_response
    frequencies_hz: [0.08, 0.1, 0.125, 0.16, 0.25, 0.4, 0.63]
    gain_error_db: 1.5
    phase_error_deg: 15
    peak_db: 6              # a demo requirement (|theta/theta_cmd| peaks at 3.8 dB at tilt 0, 8.7 dB at 45)
stages:
  - {name: nominal, method: nominal}
  - {name: grid, method: grid, axes: [tilt_deg, M_w_scale], points: 65}
  - {name: map, method: polynomial, axes: [tilt_deg, M_w_scale], criterion: damped}
  - name: robustness
    method: mu
    study: qtw_robustness
    schedules: [baseline, A, B, C]
    weights: [WP0, WP1]
  - name: hil_worst
    method: hil
    points: worst
    from: grid
    count: 3
  - name: hil_transition
    method: hil
    points: named
    named:
      - {tilt_deg: 0}
      - {tilt_deg: 45}
      - {tilt_deg: 90}
    manoeuvres:
      - pitch_step
      - {doublet: {amplitude_deg: 3, half_period_s: 1.0, tail_s: 10}}
      - {sweep: {amplitude_deg: 2, f0_hz: 0.04, f1_hz: 1.0, duration_s: 30, tail_s: 10}}
rig:
  mode: local
  step: lockstep
  plant_rate_hz: 200
  start_s: 0.5
  noise_seed: 2026
  sensors:
    theta: {noise_std: 0.0005, quantum: 0.0001}
    q: {noise_std: 0.001, delay_steps: 1}
  actuators:
    d_flelv_CP: {min_pct: -100, max_pct: 100, rate_limit: 400}
