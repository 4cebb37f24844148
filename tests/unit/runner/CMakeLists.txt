clearrig_add_gtest(test_runner unit SOURCES runner_test.cc hil_plan_test.cc hil_stations_test.cc shard_test.cc LIBS clearance_runner)
