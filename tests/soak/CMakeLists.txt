# The soak (label soak): an hour of simulated lockstep time, about ten minutes of wall time. Not
# in tools/run-tests.sh; run it with
#   cd build && ctest -L soak --output-on-failure        (BCNAV_SOAK_SECONDS=600 for a short one)
# Own binary: it counts heap allocations (replaces the allocator), so no sanitizers.
bcnav_gtest(test_soak LABEL soak TIMEOUT 3600
  SOURCES test_soak.cpp ${PROJECT_SOURCE_DIR}/tests/support/alloc_counter.cpp
  LIBS bcnav_controller bcnav_hal_dds bcnav_test_process)
add_dependencies(test_soak bcnav-sim bcnav-record)
