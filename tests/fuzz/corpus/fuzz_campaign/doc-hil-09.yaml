rig:
  mode: inprocess
  step: lockstep
  plant_rate_hz: 200
  start_s: 0.5
  noise_seed: 2026
  sensors:
    theta: {noise_std: 0.0005, quantum: 0.0001}
    q: {noise_std: 0.001, delay_steps: 1}
  actuators:
    d_flelv_CP: {min_pct: -100, max_pct: 100, rate_limit: 400}
