add_executable(bench_mu bench_mu.cc)
clearrig_set_warnings(bench_mu)
target_link_libraries(bench_mu PRIVATE clearance_mu benchmark::benchmark benchmark::benchmark_main)
