# bench_web: wrk against the embedded server on loopback (bounded duration). Not a ctest test;
# run it by hand: build-*/tests/bench/web/bench_web [--duration 5 --threads 2 --connections 16]
add_executable(bench_web bench_web.cc)
clearrig_set_warnings(bench_web)
target_include_directories(bench_web PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(bench_web PRIVATE clearrig_web clearrig_db)
