add_executable(bench_lti bench_lti.cc)
clearrig_set_warnings(bench_lti)
target_link_libraries(bench_lti PRIVATE clearance_lti benchmark::benchmark)
