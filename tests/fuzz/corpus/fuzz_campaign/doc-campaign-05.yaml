scas:
  pi_rate:                    # u_cas = k_p e + k_i ∫e, effector_j = u_cas + k_rate[j] q (seed 002's structure)
    name: my_pi
    effectors: [de]           # 1..4 plant inputs
    schedule_parameter: V     # optional; then one breakpoint per gain set
    breakpoints: [20, 40]
    gains: [{k_p: -20, k_i: -10, k_rate: [5]}, {k_p: -10, k_i: -5, k_rate: [2]}]
    # attitude_output (theta), rate_output (q), command_input (theta_cmd), flag_parameter +
    # flag_gains, output_min / output_max, integrator_limit, description
