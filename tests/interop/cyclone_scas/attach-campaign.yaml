# Small attach campaign for the Cyclone SCAS interop check (rig-plant + a SCAS on domain 230).
campaign: cyclone-interop
description: one hil stage, two points, pitch step + doublet, flown on an attached rig
seed: 2026
model: {builtin: qtw}
scas: baseline
parameters:
  - {name: tilt_deg, range: [0, 90], nominal: 15}
  - {name: M_w_scale, range: [0.0, 3.0], nominal: 1.0}
criteria:
  - name: pitch_step
    type: step_response
    amplitude_rad: 0.05
    duration_s: 10
    dt_s: 0.02
    overshoot_pct: 70
    settling_time_s: 30
  - name: pitch_doublet
    type: doublet_response
    return_band_pct: 10
    return_time_s: 8
    peak_pct: 150
stages:
  - name: hil_small
    method: hil
    points: named
    named:
      - {tilt_deg: 0}
      - {tilt_deg: 45, M_w_scale: 2.5}
    manoeuvres:
      - pitch_step
      - {doublet: {amplitude_deg: 3, half_period_s: 1.0, tail_s: 10}}
rig:
  mode: attach
  domain: 230
  step: lockstep
  plant_rate_hz: 200
  start_s: 0.5
  noise_seed: 2026
  sensors:
    theta: {noise_std: 0.0005, quantum: 0.0001}
    q: {noise_std: 0.001, delay_steps: 1}
  actuators:
    d_flelv_CP: {min_pct: -100, max_pct: 100, rate_limit: 400}
