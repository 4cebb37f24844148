# The `clearance` executable: core + adapters (db, web, rig).
set(cli_sources main.cc models_cmd.cc model_report.cc run_cmd.cc run_support.cc selfcheck_cmd.cc
  serve_cmd.cc demo_cmd.cc compare_cmd.cc merge_cmd.cc submit_cmd.cc check_cmd.cc conformance_cmd.cc report_cmd.cc junit.cc)
add_executable(clearance ${cli_sources})
clearrig_set_warnings(clearance)
target_compile_definitions(clearance PRIVATE CLEARRIG_VERSION="${CLEARRIG_VERSION}" CLEARRIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CLEARRIG_BUILD_INFO="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}, ${CMAKE_BUILD_TYPE}")
target_include_directories(clearance PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(clearance PRIVATE clearance_util clearance_models clearance_lti clearance_campaign
  clearance_runner clearance_prob clearance_poly clearance_mu clearrig_db clearrig_compare clearrig_web clearrig_rig clearrig_rig_campaign
  CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads)
