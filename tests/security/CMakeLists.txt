# DDS-Security tests (label security): make-pki.sh's identities on real Fast DDS participants.
clearrig_add_gtest(test_rig_security security
  SOURCES rig_security_test.cc
  LIBS clearrig_rig
  TIMEOUT 180)
target_include_directories(test_rig_security PRIVATE ${PROJECT_SOURCE_DIR})

# Whole rigs: a secure local rig's verdicts equal the plain rig's; a participant without a
# certificate sees no endpoint of a secure rig; missing files refused (shell, real processes).
add_test(NAME security_campaign
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/security_campaign_test.sh $<TARGET_FILE:clearance>
          $<TARGET_FILE:rig-plant> $<TARGET_FILE:rig-scas> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/security_campaign_work)
set_tests_properties(security_campaign PROPERTIES LABELS security TIMEOUT 480 SKIP_RETURN_CODE 77)

# A stranger without a certificate that tries to drive and read a rig (the lab test's secure
# case runs it on the lab's rogue host during a secure campaign).
add_executable(rogue-injector rogue_injector.cc)
clearrig_set_warnings(rogue-injector)
target_include_directories(rogue-injector PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(rogue-injector PRIVATE clearrig_rig CLI11::CLI11)
