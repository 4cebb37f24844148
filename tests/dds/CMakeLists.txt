# DDS tests (label dds): real participants on the loopback profile, separate processes.
add_executable(dds_peer dds_peer.cc)
clearrig_set_warnings(dds_peer)
target_link_libraries(dds_peer PRIVATE clearrig_rig)

clearrig_add_gtest(test_dds dds
  SOURCES dds_roundtrip_test.cc dds_locator_test.cc dds_discovery_test.cc dds_profile_test.cc
          convert_test.cc dds_hostile_test.cc dds_concurrent_test.cc
  LIBS clearrig_rig
  TIMEOUT 120)
target_compile_definitions(test_dds PRIVATE CLEARRIG_DDS_PEER="$<TARGET_FILE:dds_peer>")
target_include_directories(test_dds PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(test_dds dds_peer)
