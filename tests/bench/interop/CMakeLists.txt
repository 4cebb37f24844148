# bench_interop (issue 21): lockstep steps/s of the C SCAS on Cyclone DDS (tests/interop/
# cyclone_scas) against rig-scas on the same rig-plant, alternating in one process. Built only
# when the Cyclone SCAS is (Cyclone DDS installed).
if(TARGET cyclone-scas)
  add_executable(bench_interop bench_interop.cc)
  clearrig_set_warnings(bench_interop)
  target_include_directories(bench_interop PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(bench_interop PRIVATE clearrig_rig clearance_models CLI11::CLI11)
  target_compile_definitions(bench_interop PRIVATE CLEARRIG_RIG_PLANT="$<TARGET_FILE:rig-plant>"
                                                   CLEARRIG_RIG_SCAS="$<TARGET_FILE:rig-scas>"
                                                   CLEARRIG_CYCLONE_SCAS="$<TARGET_FILE:cyclone-scas>"
                                                   CLEARRIG_DDS_PROFILE_FILE="${CLEARRIG_DDS_PROFILE}")
  add_dependencies(bench_interop rig-plant rig-scas cyclone-scas)
endif()
