# Allocation tests replace the global operator new, so they run in their own binaries and only
# in builds without sanitizers.
bcnav_gtest(test_sensor_alloc LABEL alloc
  SOURCES sensor_alloc_test.cpp ${PROJECT_SOURCE_DIR}/tests/support/alloc_counter.cpp
  LIBS bcnav_sim_sensors)
