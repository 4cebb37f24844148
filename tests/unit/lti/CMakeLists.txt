clearrig_add_gtest(test_lti unit
  SOURCES
    interconnect_test.cc
    freq_response_test.cc
    modal_test.cc
    charpoly_test.cc
    discretize_test.cc
    hinf_test.cc
    margins_test.cc
  LIBS clearance_lti)
