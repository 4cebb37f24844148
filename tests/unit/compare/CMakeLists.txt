# The comparison library's own unit tests: stage findings and mu peaks on hand-made stages
# with closed-form answers (the end-to-end gate is tests/cli/compare_test.cc).
clearrig_add_gtest(test_compare_lib unit
  SOURCES findings_test.cc
  LIBS clearrig_compare
  TIMEOUT 60)
