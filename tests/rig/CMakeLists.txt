# Rig tests (label rig): real rig-plant / rig-scas processes on the loopback profile.
clearrig_add_gtest(test_rig rig
  SOURCES rig_lockstep_test.cc rig_fault_injection_test.cc rig_offline_test.cc rig_trace_gaps_test.cc rig_inprocess_lockstep_test.cc rig_node_output_test.cc rig_trace_drop_test.cc rig_peers_test.cc rig_rediscovery_test.cc
  LIBS clearrig_rig clearance_models
  TIMEOUT 240)
target_compile_definitions(test_rig PRIVATE CLEARRIG_RIG_PLANT="$<TARGET_FILE:rig-plant>"
                                            CLEARRIG_RIG_SCAS="$<TARGET_FILE:rig-scas>")
target_include_directories(test_rig PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(test_rig rig-plant rig-scas)

# The rig behind hil stages (campaign rig section, RigFlier, CampaignRig): its own process, so
# its own DDS domain next to test_rig's.
clearrig_add_gtest(test_rig_campaign rig
  SOURCES rig_flier_test.cc rig_campaign_cli_test.cc rig_manoeuvre_test.cc rig_inprocess_test.cc
  LIBS clearrig_rig_campaign clearance_campaign clearrig_web clearrig_db SQLite::SQLite3 nlohmann_json::nlohmann_json
  TIMEOUT 300)
target_compile_definitions(test_rig_campaign PRIVATE CLEARRIG_RIG_PLANT="$<TARGET_FILE:rig-plant>"
                                                     CLEARRIG_RIG_SCAS="$<TARGET_FILE:rig-scas>"
                                                     CLEARANCE_EXE="$<TARGET_FILE:clearance>")
target_include_directories(test_rig_campaign PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(test_rig_campaign rig-plant rig-scas clearance)

# Slow parties and SIGTERM (issue 24): every disturbed run is the quiet one or a rig fault; every
# node stops within 1 s of SIGTERM. Three ctest entries of one binary, so -j2 runs them side by
# side (each on DDS domains of its own).
add_executable(rig_test_driver rig_test_driver.cc)
clearrig_set_warnings(rig_test_driver)
target_link_libraries(rig_test_driver PRIVATE clearrig_rig clearance_models GTest::gtest Threads::Threads)
target_include_directories(rig_test_driver PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(rig_test_driver PRIVATE CLEARRIG_RIG_PLANT="$<TARGET_FILE:rig-plant>" CLEARRIG_RIG_SCAS="$<TARGET_FILE:rig-scas>")
add_executable(test_rig_slow rig_slow_party_test.cc rig_sigterm_test.cc)
clearrig_set_warnings(test_rig_slow)
target_link_libraries(test_rig_slow PRIVATE clearrig_rig clearance_models GTest::gtest GTest::gtest_main Threads::Threads)
target_compile_definitions(test_rig_slow PRIVATE CLEARRIG_RIG_PLANT="$<TARGET_FILE:rig-plant>"
                                                 CLEARRIG_RIG_SCAS="$<TARGET_FILE:rig-scas>"
                                                 CLEARRIG_TEST_DRIVER="$<TARGET_FILE:rig_test_driver>"
                                                 CLEARANCE_EXE="$<TARGET_FILE:clearance>"
                                                 CLEARRIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(test_rig_slow PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(test_rig_slow rig-plant rig-scas rig_test_driver clearance)
foreach(part IN ITEMS "SlowDriver.*" "SlowNode.*" "Sigterm.*" "CpuLoad.*")
  string(REGEX REPLACE "\\..*" "" part_name "${part}")
  add_test(NAME test_rig_slow_${part_name} COMMAND test_rig_slow --gtest_color=no --gtest_filter=${part})
  set_tests_properties(test_rig_slow_${part_name} PROPERTIES LABELS rig TIMEOUT 600
    ENVIRONMENT "CLEARRIG_SOURCE_DIR=${PROJECT_SOURCE_DIR};CLEARRIG_BINARY_DIR=${PROJECT_BINARY_DIR};FASTRTPS_DEFAULT_PROFILES_FILE=${CLEARRIG_DDS_PROFILE}")
endforeach()
# The CPU-load scenario brings its own load (three busy loops): nothing else beside it.
set_tests_properties(test_rig_slow_CpuLoad PROPERTIES RUN_SERIAL TRUE)
# The timing scenarios do not share the machine with the three-station campaign (nine busy
# processes): one lock each, all three held by stations_campaign (tests/stations/), so the
# slow-party scenarios may still run beside each other.
set_tests_properties(test_rig_slow_SlowDriver PROPERTIES RESOURCE_LOCK rig_timing_driver)
set_tests_properties(test_rig_slow_SlowNode PROPERTIES RESOURCE_LOCK rig_timing_node)
set_tests_properties(test_rig_slow_Sigterm PROPERTIES RESOURCE_LOCK rig_timing_sigterm)
