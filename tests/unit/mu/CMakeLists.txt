clearrig_add_gtest(test_mu_bounds unit SOURCES mu_bounds_test.cc LIBS clearance_mu)
clearrig_add_gtest(test_mu_workflows unit SOURCES workflow_test.cc LIBS clearance_mu)
clearrig_add_gtest(test_mu_qtw_loop unit SOURCES qtw_loop_test.cc LIBS clearance_mu clearance_models)
clearrig_add_gtest(test_mu_model_studies unit SOURCES model_studies_test.cc LIBS clearance_mu TIMEOUT 900)
