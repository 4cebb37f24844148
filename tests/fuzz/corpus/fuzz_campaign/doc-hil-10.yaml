criteria:
  # ... stable, damped (d_region) ...
  - {name: pitch_step, type: step_response, amplitude_rad: 0.05, duration_s: 40, dt_s: 0.02,
     overshoot_pct: 70, settling_time_s: 30}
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
    peak_db: 6
stages:
  # ... nominal, grid, map, robustness ...
  - {name: hil_worst, method: hil, points: worst, from: grid, count: 3}   # pitch steps only
  - name: hil_transition
    method: hil
    points: named
    named: [{tilt_deg: 0}, {tilt_deg: 45}, {tilt_deg: 90}]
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
