# Probabilistic (randomized) clearance methods of seed 000: sample sizes, Clopper-Pearson,
# reproducible sampling, RSRA/RPRA, probability degradation, best-gain selection, RGS and PP.
add_library(clearance_prob
  random.cc
  sample_size.cc
  parameter_space.cc
  rsra.cc
  degradation.cc
  modal_spec.cc
  pole_placement.cc
  rgs.cc
)
clearrig_core_library(clearance_prob)
find_package(Threads REQUIRED)
target_link_libraries(clearance_prob PUBLIC Threads::Threads)
