clearrig_add_gtest(test_db db
  SOURCES
    store_test.cc
    migration_test.cc
    crash_test.cc
  LIBS clearrig_db clearrig_web
  TIMEOUT 120)
