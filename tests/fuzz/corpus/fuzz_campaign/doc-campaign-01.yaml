model:
  builtin: qtw          # `clearance models` lists the built-in models: qtw, mh1000
  point: "15"           # optional: start from a named operating point
  fixed: {tilt_deg: 15} # optional: set model parameters that are not uncertain
