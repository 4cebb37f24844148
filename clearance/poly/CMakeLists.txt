# Polynomial (parameter-space D-stability) clearance method, seed 001.
add_library(clearance_poly
  polynomial_roots.cc
  zero_exclusion.cc
  affine_fit.cc
  polynomial_method.cc
  detail/box_grid.cc
  detail/evaluation_cache.cc
  detail/box_fits.cc
  detail/box_outcomes.cc
  detail/procedure1.cc
  detail/procedure2.cc
  detail/validation.cc
  detail/map_refinement.cc
)
clearrig_core_library(clearance_poly)
target_link_libraries(clearance_poly PUBLIC clearance_results clearance_geometry clearance_lti)
