clearrig_add_gtest(test_prob unit
  SOURCES sample_size_test.cc random_test.cc rsra_test.cc degradation_test.cc synthesis_test.cc
  LIBS clearance_prob)
