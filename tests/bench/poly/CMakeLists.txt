add_executable(bench_poly bench_poly.cc)
clearrig_set_warnings(bench_poly)
target_link_libraries(bench_poly PRIVATE clearance_poly benchmark::benchmark)
