# The clearance regression gate: `clearance compare`, the JUnit report and the committed
# baselines of tests/regression/. Included from tests/cli/CMakeLists.txt.
set(gate_cli_dir ${PROJECT_SOURCE_DIR}/clearance/cli)

# The comparison library on databases filled through the store; its end-to-end part runs the
# executable.
clearrig_add_gtest(test_compare cli
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/compare_test.cc
  LIBS clearrig_compare clearrig_db yaml-cpp CLI11::CLI11 nlohmann_json::nlohmann_json TIMEOUT 600)
target_include_directories(test_compare PRIVATE ${PROJECT_SOURCE_DIR})
option(CLEARRIG_GATE_E2E "Run the end-to-end gate tests with the clearance executable" ON)
if(TARGET clearance AND CLEARRIG_GATE_E2E)
  target_compile_definitions(test_compare PRIVATE CLEARANCE_EXE="$<TARGET_FILE:clearance>"
    CLEARRIG_SOURCE="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_compare clearance)
endif()

# JUnit XML of real runs, validated with xmllint against tests/cli/junit.xsd.
if(TARGET clearance_runner AND TARGET clearance_campaign)
  find_program(CLEARRIG_XMLLINT xmllint)
  clearrig_add_gtest(test_junit cli
    SOURCES ${CMAKE_CURRENT_LIST_DIR}/junit_test.cc ${gate_cli_dir}/junit.cc
    LIBS clearrig_compare clearance_runner clearance_campaign clearrig_db yaml-cpp CLI11::CLI11 nlohmann_json::nlohmann_json
    TIMEOUT 600)
  target_include_directories(test_junit PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(test_junit PRIVATE
    JUNIT_XSD="${CMAKE_CURRENT_LIST_DIR}/junit.xsd"
    XMLLINT="${CLEARRIG_XMLLINT}"
    CLEARRIG_SOURCE="${PROJECT_SOURCE_DIR}")
endif()

# This project's own gate: fresh runs of the regression campaigns against the committed
# baselines (tests/regression/check.sh; docs/ci.md).
if(TARGET clearance)
  add_test(NAME regression_gate
    COMMAND bash ${PROJECT_SOURCE_DIR}/tests/regression/check.sh $<TARGET_FILE:clearance>
      ${CMAKE_CURRENT_BINARY_DIR}/regression-gate)
  set_tests_properties(regression_gate PROPERTIES LABELS cli TIMEOUT 600)
endif()
