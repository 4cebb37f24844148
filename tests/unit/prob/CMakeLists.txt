set(prob_test_sources sample_size_test.cc random_test.cc rsra_test.cc degradation_test.cc synthesis_test.cc
  parallel_chunks_test.cc)
if(TARGET clearance_models)
  list(APPEND prob_test_sources mh1000_workflow_test.cc)
endif()
clearrig_add_gtest(test_prob unit
  SOURCES ${prob_test_sources}
  LIBS clearance_prob)
