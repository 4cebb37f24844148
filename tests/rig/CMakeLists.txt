# Rig tests (label rig): real rig-plant / rig-scas processes on the loopback profile.
clearrig_add_gtest(test_rig rig
  SOURCES rig_lockstep_test.cc rig_fault_injection_test.cc rig_offline_test.cc
  LIBS clearrig_rig clearance_models
  TIMEOUT 240)
target_compile_definitions(test_rig PRIVATE CLEARRIG_RIG_PLANT="$<TARGET_FILE:rig-plant>"
                                            CLEARRIG_RIG_SCAS="$<TARGET_FILE:rig-scas>")
target_include_directories(test_rig PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(test_rig rig-plant rig-scas)
