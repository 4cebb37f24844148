# Rig core without transport (label unit): plant emulator noise, the one PRNG, real-time
# allocation counts. No DDS participant is created here.
clearrig_add_gtest(test_rig_core unit SOURCES rig_random_test.cc node_lifecycle_test.cc LIBS clearrig_rig_sim)
# Its own binary: it replaces the global operator new to count allocations.
clearrig_add_gtest(test_rig_rt unit SOURCES rig_rt_alloc_test.cc LIBS clearrig_rig_sim)
# Lab network settings on a participant QoS (no participant created).
clearrig_add_gtest(test_rig_lab_network unit SOURCES lab_network_test.cc LIBS clearrig_rig)
# The node loops on the in-process transport, against the offline loop (no DDS participant).
clearrig_add_gtest(test_rig_inprocess unit SOURCES inprocess_rig_test.cc LIBS clearrig_rig_sim)
# The SCAS conformance kit's rule check on offline recordings (no DDS participant is created;
# the kit against real SCAS processes is tests/interop/).
clearrig_add_gtest(test_rig_conformance unit SOURCES conformance_rules_test.cc LIBS clearrig_rig_campaign)
