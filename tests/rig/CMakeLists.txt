# Rig tests (label rig): real rig-plant / rig-scas processes on the loopback profile.
clearrig_add_gtest(test_rig rig
  SOURCES rig_lockstep_test.cc rig_fault_injection_test.cc rig_offline_test.cc
  LIBS clearrig_rig clearance_models
  TIMEOUT 240)
target_compile_definitions(test_rig PRIVATE CLEARRIG_RIG_PLANT="$<TARGET_FILE:rig-plant>"
                                            CLEARRIG_RIG_SCAS="$<TARGET_FILE:rig-scas>")
target_include_directories(test_rig PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(test_rig rig-plant rig-scas)

# The rig behind hil stages (campaign rig section, RigFlier, CampaignRig): its own process, so
# its own DDS domain next to test_rig's.
clearrig_add_gtest(test_rig_campaign rig
  SOURCES rig_flier_test.cc rig_campaign_cli_test.cc rig_manoeuvre_test.cc
  LIBS clearrig_rig_campaign clearance_campaign clearrig_db SQLite::SQLite3 nlohmann_json::nlohmann_json
  TIMEOUT 300)
target_compile_definitions(test_rig_campaign PRIVATE CLEARRIG_RIG_PLANT="$<TARGET_FILE:rig-plant>"
                                                     CLEARRIG_RIG_SCAS="$<TARGET_FILE:rig-scas>"
                                                     CLEARANCE_EXE="$<TARGET_FILE:clearance>")
target_include_directories(test_rig_campaign PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(test_rig_campaign rig-plant rig-scas clearance)
