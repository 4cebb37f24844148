add_library(clearance_lti
  state_space.cc
  interconnect.cc
  freq_response.cc
  modal.cc
)
clearrig_core_library(clearance_lti)
