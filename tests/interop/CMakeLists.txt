# Interoperability (issue 21, docs/conformance.md): a SCAS written in C on Eclipse Cyclone DDS
# 0.10 from docs/icd.md and idl/clearrig.idl alone (cyclone_scas/) flies the rig, and the SCAS
# conformance kit (`clearance conformance`) passes it and rig-scas and fails each deliberately
# broken variant with the rule it breaks. Without Cyclone DDS the C SCAS is not built and the
# test reports SKIPPED (77) for its part.
add_subdirectory(cyclone_scas)
if(TARGET clearance)
  if(TARGET cyclone-scas)
    set(cyclone_exe $<TARGET_FILE:cyclone-scas>)
  else()
    set(cyclone_exe "")
  endif()
  add_test(NAME interop_conformance
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/conformance_test.sh $<TARGET_FILE:clearance> "${cyclone_exe}"
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/conformance_work)
  # Each kit run keeps a plant and a SCAS busy; not beside the rig's timing scenarios.
  set_tests_properties(interop_conformance PROPERTIES LABELS interop TIMEOUT 900 SKIP_RETURN_CODE 77
    RESOURCE_LOCK "rig_timing_driver;rig_timing_node;rig_timing_sigterm")
endif()
