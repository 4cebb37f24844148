add_executable(bench_db bench_db.cc)
clearrig_set_warnings(bench_db)
target_link_libraries(bench_db PRIVATE clearrig_web clearrig_db clearance_runner clearance_campaign Eigen3::Eigen benchmark::benchmark)
