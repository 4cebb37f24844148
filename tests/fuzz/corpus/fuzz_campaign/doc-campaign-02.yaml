model:
  expression:                 # matrices whose entries are muparser expressions of the parameters
    name: my_model            # 1-64 of [A-Za-z0-9_-], not a built-in name (qtw, mh1000)
    description: one line     # optional
    parameters:               # non-empty; each: name (identifier), nominal, and
      - {name: a, unit: rad/s, nominal: 2.0, range: [0.4, 3.0]}     # uniform on range, or
      - {name: c, nominal: -0.8, distribution: gaussian, sigma: 0.05} # gaussian (mean = nominal), or
      - {name: k, nominal: 1.0}                                       # fixed (no range)
      # optional per parameter: unit ("-"), description, mean, valid: [min, max] (hard limits)
    states: [theta, q, q_dot] # identifiers
    inputs: [u]
    A: [[0, 1, 0], [0, 0, 1], [0, "-a * b", "-(a + b)"]]   # states x states (numbers or strings)
    B: [[0], [0], ["k"]]                                   # states x inputs
    # outputs: [...] with C: outputs x states (together; default C = I, outputs = states)
    # D: outputs x inputs (default 0)
