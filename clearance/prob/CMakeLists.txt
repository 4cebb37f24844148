# Probabilistic (randomized) clearance methods of seed 000: sample sizes, Clopper-Pearson,
# reproducible sampling, RSRA/RPRA, probability degradation, best-gain selection, RGS and PP,
# and the MH1000 workflow (needs clearance_models).
set(prob_sources
  random.cc
  sample_size.cc
  parameter_space.cc
  rsra.cc
  degradation.cc
  modal_spec.cc
  pole_placement.cc
  rgs.cc
)
if(TARGET clearance_models)
  list(APPEND prob_sources mh1000_workflow.cc)
endif()
add_library(clearance_prob ${prob_sources})
clearrig_core_library(clearance_prob)
find_package(Threads REQUIRED)
target_link_libraries(clearance_prob PUBLIC clearance_results clearance_lti Threads::Threads)
target_link_libraries(clearance_prob PUBLIC clearance_util)  # random.h: the one mixer, clearance/util/random.h
if(TARGET clearance_models)
  target_link_libraries(clearance_prob PUBLIC clearance_models)
endif()
