# bcnav-bench-sim: camera frames/s, scans/s, physics steps/s and the lockstep real-time factor.
# A benchmark, not a test: it prints figures and never fails on speed.
find_package(benchmark REQUIRED)
add_executable(bcnav-bench-sim sensors_bench.cpp physics_bench.cpp lockstep_bench.cpp)
target_link_libraries(bcnav-bench-sim PRIVATE bcnav_sim_node bcnav_lockstep_peer
                      benchmark::benchmark benchmark::benchmark_main)
bcnav_project_target(bcnav-bench-sim)
add_subdirectory(nn)  # bcnav-bench nn: the CNN against its peers

# bcnav-bench-mcap: MCAP write and read throughput (idl/mcap) on bcnav-shaped recordings, each
# against raw file I/O measured in the same run. Figures only, never a failure on speed; it
# exits 1 when a benchmark fails (an I/O error, a damaged file, a message lost).
find_package(ZLIB REQUIRED)
add_executable(bcnav-bench-mcap mcap_bench.cpp)
target_link_libraries(bcnav-bench-mcap PRIVATE bcnav_mcap bcnav_wire bcnav_sim ZLIB::ZLIB
                      benchmark::benchmark)
bcnav_project_target(bcnav-bench-mcap)
