clearrig_add_gtest(test_runner unit SOURCES runner_test.cc hil_plan_test.cc hil_stations_test.cc shard_test.cc LIBS clearance_runner)

# ThreadSanitizer on the runner's parallel paths (issue 26, docs/ci.md "Sanitizers"): the hil
# stations' work queue (worker threads, condition variable, retry, down stations) and the
# thread pool of the core (clearance/util/parallel.h), their code and tests compiled into one
# binary with -fsanitize=thread. Only these sources are instrumented: a TSan build of the whole
# project does not fit the CI budget, and Fast DDS, not instrumented, would hide or invent races.
if(NOT CLEARRIG_SANITIZE AND NOT CLEARRIG_FUZZ)
  clearrig_add_gtest(test_runner_tsan unit
    SOURCES hil_stations_test.cc ${CMAKE_CURRENT_SOURCE_DIR}/../prob/parallel_chunks_test.cc
            ${PROJECT_SOURCE_DIR}/clearance/runner/hil_stations.cc ${PROJECT_SOURCE_DIR}/clearance/util/log.cc
    LIBS Eigen3::Eigen)
  target_compile_options(test_runner_tsan PRIVATE -fsanitize=thread -fno-omit-frame-pointer -O1)
  target_link_options(test_runner_tsan PRIVATE -fsanitize=thread)
  set_property(TEST test_runner_tsan APPEND PROPERTY ENVIRONMENT "TSAN_OPTIONS=halt_on_error=1:exitcode=66")
endif()
