clearrig_add_gtest(test_cli cli SOURCES cli_test.cc model_show_test.cc LIBS clearrig_db clearance_mu SQLite::SQLite3 nlohmann_json::nlohmann_json TIMEOUT 300)
target_include_directories(test_cli PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(test_cli PRIVATE CLEARANCE_EXE="$<TARGET_FILE:clearance>")
add_dependencies(test_cli clearance)
# The clearance regression gate tests (compare, JUnit), when present.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/gate.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/gate.cmake)
endif()
