add_library(clearance_lti
  state_space.cc
)
clearrig_core_library(clearance_lti)
