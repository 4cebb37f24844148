campaign: scas-conformance
description: >
  The standard campaign of the SCAS conformance kit (`clearance conformance`, docs/conformance.md):
  the QTW-UAV with the schedule-A law of seed 002 at two points of the transition corridor, a pitch
  step and a pitch doublet each, on a 200 Hz plant with sensor noise, a sensor delay and an
  elevator rate limit. The kit flies these runs against the SCAS under test and the reference SCAS
  on the same plant and adds its behaviour cases (saturation, dropout, non-finite sensor, frame
  drop and delay, frame divider, real time, STOP/ABORT/RESET). `clearance run` flies it as any
  campaign (a local rig).
seed: 2026
model: {builtin: qtw}
scas: A
parameters:
  - {name: tilt_deg, range: [0, 90], nominal: 15}
  - {name: M_w_scale, range: [0.0, 3.0], nominal: 1.0}
criteria:
  - name: pitch_step
    type: step_response
    amplitude_rad: 0.05
    duration_s: 12
    dt_s: 0.02
    overshoot_pct: 80
    settling_time_s: 10
  - name: pitch_doublet
    type: doublet_response
    return_band_pct: 10
    return_time_s: 8
    peak_pct: 150
stages:
  - name: conformance
    method: hil
    points: named
    named:
      - {tilt_deg: 15}
      - {tilt_deg: 60, M_w_scale: 2.0}
    manoeuvres:
      - pitch_step
      - {doublet: {amplitude_deg: 3, half_period_s: 1.0, tail_s: 8}}
rig:
  mode: local
  step: lockstep
  plant_rate_hz: 200
  start_s: 0.5
  noise_seed: 7
  sensors:
    theta: {noise_std: 0.0005, quantum: 0.0001}
    q: {noise_std: 0.001, delay_steps: 1}
  actuators:
    d_flelv_CP: {min_pct: -100, max_pct: 100, rate_limit: 400}
