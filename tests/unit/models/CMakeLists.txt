clearrig_add_gtest(test_models unit
  SOURCES mh1000_model_test.cc qtw_model_test.cc fast_evaluator_test.cc discrete_scas_test.cc user_model_test.cc golden_test.cc
  LIBS clearance_models nlohmann_json::nlohmann_json)
clearrig_add_gtest(test_models_rt unit
  SOURCES discrete_scas_rt_test.cc
  LIBS clearance_models nlohmann_json::nlohmann_json)
