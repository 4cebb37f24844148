# rig: DDS layer (participant from the project profile, typed topics), the IDL <-> rig-type
# conversion layer, the DDS self-check, the rig nodes and the rig evaluator.

# The profile is embedded in the binaries so an installed binary works without the source tree.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CLEARRIG_DDS_PROFILE})
file(READ ${CLEARRIG_DDS_PROFILE} CLEARRIG_PROFILE_XML)
configure_file(embedded_profile.cc.in ${CMAKE_CURRENT_BINARY_DIR}/embedded_profile.cc @ONLY)

add_library(clearrig_rig
  rig_types.cc
  convert.cc
  dds_profile.cc
  ${CMAKE_CURRENT_BINARY_DIR}/embedded_profile.cc
  dds_node.cc
  dds_locators.cc
  dds_self_check.cc
  child_process.cc)
clearrig_set_warnings(clearrig_rig)
target_include_directories(clearrig_rig PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(clearrig_rig PRIVATE CLEARRIG_DDS_PROFILE_PATH="${CLEARRIG_DDS_PROFILE}")
target_link_libraries(clearrig_rig PUBLIC clearrig_idl clearance_lti Eigen3::Eigen Threads::Threads)
