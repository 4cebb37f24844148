# Small attach campaign for the Cyclone SCAS interop check (rig-plant + a SCAS on domain 230).
campaign: cyclone-interop-faults
description: >
  attach-campaign.yaml with frame_divider 2, tight elevator limits (saturation: anti-windup),
  a theta dropout, a frame drop: exercises L6-L8, A1, M5 and the variants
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
  frame_divider: 2
  start_s: 0.5
  noise_seed: 2026
  sensors:
    theta: {noise_std: 0.0005, quantum: 0.0001}
    q: {noise_std: 0.001, delay_steps: 1}
  actuators:
    d_flelv_CP: {min_pct: -4, max_pct: 4, rate_limit: 400}
    d_pwelv_CP: {min_pct: -4, max_pct: 4}
  faults:
    - {kind: sensor_dropout, channel: theta, start_s: 2.0, end_s: 2.5}
    - {kind: frame_drop, start_s: 4.0, end_s: 4.1}
