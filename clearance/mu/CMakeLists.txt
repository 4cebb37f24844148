# Structured singular value: bounds, frequency sweeps, skewed mu, mu-sensitivities, workflows.
add_library(clearance_mu
  block_structure.cc
  mu_bounds.cc
  mu_upper_bound.cc
  mu_lower_bound.cc
  sweep.cc
  band_certificate.cc
  skewed_mu.cc
  weight_fit.cc
  qtw_robustness.cc
  parametric_lft.cc
  model_studies.cc
)
clearrig_core_library(clearance_mu)
target_link_libraries(clearance_mu PUBLIC clearance_lti clearance_models)
