parameters:
  - name: tilt_deg           # uniform on the model's default box
  - name: M_w_scale
    range: [0.5, 1.5]        # uniform box [lo, hi], lo < hi
    nominal: 1.0             # default: the model's nominal (must lie inside the range)
  - name: C_mq
    distribution: gaussian   # uniform | gaussian | truncated_gaussian
    mean: -0.76882
    sigma: 0.01              # box-based methods use mean +/- 3 sigma
  - name: C_mdelta
    distribution: truncated_gaussian
    mean: -0.94853
    sigma: 0.015
    range: [-0.99, -0.90]
