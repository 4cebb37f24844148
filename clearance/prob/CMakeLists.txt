# Probabilistic (randomized) clearance methods of seed 000: sample sizes, Clopper-Pearson,
# RSRA/RPRA, probability degradation, best-gain selection, RGS and PP, and the MH1000 workflow
# (needs clearance_models). The parameter space and its sampler are in clearance_results.
set(prob_sources
  sample_size.cc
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
target_link_libraries(clearance_prob PUBLIC clearance_results clearance_lti clearance_util Threads::Threads)
if(TARGET clearance_models)
  target_link_libraries(clearance_prob PUBLIC clearance_models)
endif()
