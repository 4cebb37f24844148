# DDS-Security tests (label security): make-pki.sh's identities on real Fast DDS participants.
clearrig_add_gtest(test_rig_security security
  SOURCES rig_security_test.cc
  LIBS clearrig_rig
  TIMEOUT 180)
target_include_directories(test_rig_security PRIVATE ${PROJECT_SOURCE_DIR})
