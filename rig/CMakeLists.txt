# rig: DDS layer (participant from the project profile, typed topics), the IDL <-> rig-type
# conversion layer, the DDS self-check, the rig nodes (rig-plant, rig-scas), the driver
# (RigClient, LocalRig) and recording/replay.

# The profile is embedded in the binaries so an installed binary works without the source tree.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CLEARRIG_DDS_PROFILE})
file(READ ${CLEARRIG_DDS_PROFILE} CLEARRIG_PROFILE_XML)
configure_file(embedded_profile.cc.in ${CMAKE_CURRENT_BINARY_DIR}/embedded_profile.cc @ONLY)

# The rig without middleware: plant physics, SCAS stepper, the node loops on their role ports
# (rig/role_ports.h), the in-process transport and rig, recordings and the driver's rule for a
# run's end, child processes. The core's poison headers come first on its include path: an
# include of Fast DDS here (e.g. through rig/rig_bus.h) fails to compile.
add_library(clearrig_rig_sim
  rig_types.cc
  plant_emulator.cc
  scas_stepper.cc
  plant_node.cc
  scas_node.cc
  inprocess_bus.cc
  inprocess_rig.cc
  recording.cc
  test_point.cc
  child_process.cc
  domain_lease.cc)
clearrig_set_warnings(clearrig_rig_sim)
target_include_directories(clearrig_rig_sim BEFORE PRIVATE ${PROJECT_SOURCE_DIR}/cmake/core_poison)
target_include_directories(clearrig_rig_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(clearrig_rig_sim PUBLIC clearance_criteria clearance_models clearance_lti Eigen3::Eigen Threads::Threads)

add_library(clearrig_rig
  convert.cc
  recording_file.cc
  dds_profile.cc
  ${CMAKE_CURRENT_BINARY_DIR}/embedded_profile.cc
  dds_node.cc
  lab_network.cc
  dds_locators.cc
  dds_self_check.cc
  dds_peers.cc
  dds_security.cc
  rig_bus.cc
  dds_nodes.cc
  rig_client.cc)
clearrig_set_warnings(clearrig_rig)
target_include_directories(clearrig_rig PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(clearrig_rig PRIVATE CLEARRIG_DDS_PROFILE_PATH="${CLEARRIG_DDS_PROFILE}"
                                                CLEARRIG_RIG_BIN_DIR="${CMAKE_CURRENT_BINARY_DIR}")
find_package(OpenSSL REQUIRED)  # DDS-Security: the identity certificate's validity, checked before Fast DDS loads it
target_link_libraries(clearrig_rig PUBLIC clearrig_rig_sim clearrig_idl PRIVATE OpenSSL::Crypto)

# The rig behind the runner's hil stages: the campaign's rig section, RigFlier, CampaignRig.
add_library(clearrig_rig_campaign rig_flier.cc conformance.cc)
clearrig_set_warnings(clearrig_rig_campaign)
target_link_libraries(clearrig_rig_campaign PUBLIC clearrig_rig clearance_campaign clearance_runner clearance_util)

foreach(node plant scas)
  add_executable(rig-${node} rig_${node}_main.cc node_main.cc)
  clearrig_set_warnings(rig-${node})
  target_link_libraries(rig-${node} PRIVATE clearrig_rig CLI11::CLI11)
endforeach()
