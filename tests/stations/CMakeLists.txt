# Several rig stations in one campaign (issue 19, docs/hil.md "Several rig stations"): real
# rig-plant + rig-scas on loopback, one DDS domain per station; a SCAS killed mid-campaign, a
# station attached late, the runner killed and resumed, every station down, bad entries.
if(TARGET clearance)
  add_test(NAME stations_campaign
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stations_campaign_test.sh $<TARGET_FILE:clearance>
            $<TARGET_FILE:rig-plant> $<TARGET_FILE:rig-scas> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/stations_work)
  # Not beside the rig's timing scenarios (tests/rig/CMakeLists.txt): three stations keep both
  # cores busy.
  set_tests_properties(stations_campaign PROPERTIES LABELS rig TIMEOUT 600 SKIP_RETURN_CODE 77
    RESOURCE_LOCK "rig_timing_driver;rig_timing_node;rig_timing_sigterm")
endif()
