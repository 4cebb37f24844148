add_library(clearance_runner method.cc methods_basic.cc methods_polynomial.cc methods_probabilistic.cc methods_mu.cc methods_hil.cc
  model_evaluator.cc runner.cc hil.cc hil_stations.cc shard.cc)
clearrig_core_library(clearance_runner)
target_link_libraries(clearance_runner PUBLIC clearance_campaign clearance_criteria clearance_models clearance_poly
  clearance_prob clearance_mu clearance_util Threads::Threads)
