clearrig_add_gtest(test_cli cli SOURCES cli_test.cc model_show_test.cc LIBS clearrig_db clearance_mu SQLite::SQLite3 nlohmann_json::nlohmann_json TIMEOUT 300)
target_include_directories(test_cli PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(test_cli PRIVATE CLEARANCE_EXE="$<TARGET_FILE:clearance>")
add_dependencies(test_cli clearance)
# The clearance regression gate tests (compare, JUnit), when present.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/gate.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/gate.cmake)
endif()

# Every example campaign of deploy/campaigns/ through the real executable (issue 4). A campaign
# with a hil stage starts the local rig, so the rig executables must be built too.
clearrig_add_gtest(test_cli_campaigns cli SOURCES deploy_campaigns_test.cc
  LIBS clearrig_web clearrig_db yaml-cpp nlohmann_json::nlohmann_json TIMEOUT 240)
target_include_directories(test_cli_campaigns PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(test_cli_campaigns PRIVATE CLEARANCE_EXE="$<TARGET_FILE:clearance>"
  CLEARRIG_SOURCE="${PROJECT_SOURCE_DIR}")
add_dependencies(test_cli_campaigns clearance)
foreach(rig_exe rig-plant rig-scas)
  if(TARGET ${rig_exe})
    add_dependencies(test_cli_campaigns ${rig_exe})
  endif()
endforeach()

# A grid on a user model checked against its closed-form stable region, and `run --serve`
# watched over HTTP while it runs.
clearrig_add_gtest(test_cli_user cli SOURCES user_model_grid_test.cc run_serve_test.cc damaged_db_test.cc report_test.cc
  LIBS clearrig_web clearrig_db nlohmann_json::nlohmann_json TIMEOUT 240)
target_include_directories(test_cli_user PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(test_cli_user PRIVATE CLEARANCE_EXE="$<TARGET_FILE:clearance>")
add_dependencies(test_cli_user clearance)

# Cluster shards without a cluster: run --shard I/N, merge, and the merged database row by row
# against a single run (docs/cluster.md; the Slurm test is tests/cluster/).
clearrig_add_gtest(test_shard_merge cli SOURCES shard_merge_test.cc
  LIBS clearrig_db nlohmann_json::nlohmann_json TIMEOUT 300)
target_include_directories(test_shard_merge PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(test_shard_merge PRIVATE CLEARANCE_EXE="$<TARGET_FILE:clearance>")
add_dependencies(test_shard_merge clearance)

# SIGKILL soak, short (issue 26, docs/ci.md "SIGKILL soak"): `run` killed at random moments
# across every method and resumed until done, compared with an uninterrupted run; `serve`
# killed under wrk load. Long: tests/cli/soak_test.sh build/clearance/cli/clearance /tmp/soak 50.
add_test(NAME soak_kill_resume
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/soak_test.sh $<TARGET_FILE:clearance> ${CMAKE_CURRENT_BINARY_DIR}/soak_work 4)
set_tests_properties(soak_kill_resume PROPERTIES LABELS cli TIMEOUT 600 SKIP_RETURN_CODE 77)
