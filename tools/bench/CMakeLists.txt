# bcnav-bench-sim: camera frames/s, scans/s, physics steps/s and the lockstep real-time factor.
# A benchmark, not a test: it prints figures and never fails on speed.
find_package(benchmark REQUIRED)
add_executable(bcnav-bench-sim sensors_bench.cpp physics_bench.cpp lockstep_bench.cpp)
target_link_libraries(bcnav-bench-sim PRIVATE bcnav_sim_node bcnav_lockstep_peer
                      benchmark::benchmark benchmark::benchmark_main)
bcnav_project_target(bcnav-bench-sim)
add_subdirectory(nn)  # bcnav-bench nn: the CNN against its peers
