clearrig_add_gtest(test_models unit
  SOURCES mh1000_model_test.cc qtw_model_test.cc fast_evaluator_test.cc
  LIBS clearance_models)
