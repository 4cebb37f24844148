clearrig_add_gtest(poly_unit_test unit
  SOURCES d_region_test.cc polynomial_roots_test.cc affine_fit_test.cc zero_exclusion_test.cc
          polynomial_method_test.cc
  LIBS clearance_poly)
