# The rig across a lab network (issue 25, docs/lab.md): three network namespaces on a bridge,
# the discovery server, rig-plant, rig-scas and `clearance run` each on its host. Needs root
# (CAP_NET_ADMIN); without it the test reports SKIPPED (exit 77), never a silent pass.
if(TARGET clearance AND TARGET rig-plant AND TARGET rig-scas)
  add_test(NAME lab_rig
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lab_rig_test.sh $<TARGET_FILE:clearance>
      $<TARGET_FILE:rig-plant> $<TARGET_FILE:rig-scas> ${PROJECT_SOURCE_DIR}
      ${CMAKE_CURRENT_BINARY_DIR}/lab-rig)
  set_tests_properties(lab_rig PROPERTIES LABELS lab TIMEOUT 900 SKIP_RETURN_CODE 77
    RUN_SERIAL TRUE)
endif()

# The systemd units, host env files and install-units.sh of deploy/lab/ (docs/lab.md, "Lab
# deployment with systemd"). lab_units_verify needs no root (systemd-analyze verify, the units'
# settings, check-env.sh); lab_units_run runs the units' command lines on the namespace lab
# (root; SKIPPED, exit 77, without it).
if(TARGET clearance AND TARGET rig-plant AND TARGET rig-scas)
  foreach(mode verify run)
    add_test(NAME lab_units_${mode}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lab_units_test.sh ${mode} $<TARGET_FILE:clearance>
        $<TARGET_FILE:rig-plant> $<TARGET_FILE:rig-scas> ${PROJECT_SOURCE_DIR}
        ${CMAKE_CURRENT_BINARY_DIR}/lab-units-${mode})
  endforeach()
  set_tests_properties(lab_units_verify PROPERTIES LABELS unit TIMEOUT 120 SKIP_RETURN_CODE 77)
  set_tests_properties(lab_units_run PROPERTIES LABELS lab TIMEOUT 180 SKIP_RETURN_CODE 77
    RUN_SERIAL TRUE)
endif()
