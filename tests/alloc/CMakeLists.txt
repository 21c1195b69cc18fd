# Allocation tests replace the global operator new, so they run in their own binaries and only
# in builds without sanitizers.
bcnav_gtest(test_sensor_alloc LABEL alloc
  SOURCES sensor_alloc_test.cpp ${PROJECT_SOURCE_DIR}/tests/support/alloc_counter.cpp
  LIBS bcnav_sim_sensors)

# The CNN after start-up: forward, int8 forward, training, int8 refresh and the weight
# hand-over, on one and two threads, allocate nothing.
bcnav_gtest(test_nn_alloc LABEL alloc TIMEOUT 300
  SOURCES nn_alloc_test.cpp ${PROJECT_SOURCE_DIR}/tests/support/alloc_counter.cpp
  LIBS bcnav_nn)
