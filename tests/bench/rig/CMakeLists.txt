# bench_rig (issue 9, performance): lockstep rig throughput and round-trip latency against a
# bare Fast DDS ping-pong (bench_rig_peer, same types, same profile) and a bare pipe ping-pong;
# real-time wake-up jitter of rig-plant against a bare clock_nanosleep loop. A plain main: the
# figures are multi-process percentiles, not Google Benchmark iterations.
add_executable(bench_rig_peer bench_rig_peer.cc)
clearrig_set_warnings(bench_rig_peer)
target_link_libraries(bench_rig_peer PRIVATE clearrig_rig)

add_executable(bench_rig bench_rig.cc)
clearrig_set_warnings(bench_rig)
target_include_directories(bench_rig PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(bench_rig PRIVATE clearrig_rig clearance_models CLI11::CLI11)
target_compile_definitions(bench_rig PRIVATE CLEARRIG_RIG_PLANT="$<TARGET_FILE:rig-plant>"
                                             CLEARRIG_RIG_SCAS="$<TARGET_FILE:rig-scas>"
                                             CLEARRIG_BENCH_PEER="$<TARGET_FILE:bench_rig_peer>")
add_dependencies(bench_rig rig-plant rig-scas bench_rig_peer)
