scas:
  static_feedback:            # u_c = -K y + v; closed-loop inputs "<u>_cmd"
    name: P
    measured_outputs: [theta] # plant outputs y
    controlled_inputs: [u]    # plant inputs u_c
    gain: [[6]]               # K: controlled_inputs x measured_outputs
    # rate_output (q), output_min / output_max (rig only), description
