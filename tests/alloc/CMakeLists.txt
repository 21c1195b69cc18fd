# Allocation tests replace the global operator new, so they run in their own binaries and only
# in builds without sanitizers.
bcnav_gtest(test_sensor_alloc LABEL alloc
  SOURCES test_sensor_alloc.cpp ${PROJECT_SOURCE_DIR}/tests/support/alloc_counter.cpp
  LIBS bcnav_sim_sensors)

# The CNN after start-up: forward, int8 forward, training, int8 refresh and the weight
# hand-over, on one and two threads, allocate nothing.
bcnav_gtest(test_nn_alloc LABEL alloc TIMEOUT 300
  SOURCES test_nn_alloc.cpp ${PROJECT_SOURCE_DIR}/tests/support/alloc_counter.cpp
  LIBS bcnav_nn)

# The DDS board's control-thread side (clock, sensor reads, drive and telemetry writes) against
# bcnav-sim in lockstep allocates nothing after warm-up.
bcnav_gtest(test_hal_dds_alloc LABEL alloc TIMEOUT 180
  SOURCES test_hal_dds_alloc.cpp ${PROJECT_SOURCE_DIR}/tests/support/alloc_counter.cpp
  LIBS bcnav_hal_dds bcnav_test_process)
add_dependencies(test_hal_dds_alloc bcnav-sim)

# The whole controller: 1,000 ticks after warm-up on the loopback and the DDS board, float and
# int8, training inline and on the learner thread - zero allocations on the control thread.
bcnav_gtest(test_controller_alloc LABEL alloc TIMEOUT 600
  SOURCES test_controller_alloc.cpp ${PROJECT_SOURCE_DIR}/tests/support/alloc_counter.cpp
  LIBS bcnav_controller bcnav_hal_loopback bcnav_hal_dds bcnav_test_process)
add_dependencies(test_controller_alloc bcnav-sim)

# The learner's data path: replay buffer add/sample/read and augmentation allocate nothing after
# the buffer is made.
bcnav_gtest(test_learn_alloc LABEL alloc
  SOURCES test_learn_alloc.cpp ${PROJECT_SOURCE_DIR}/tests/support/alloc_counter.cpp
  LIBS bcnav_learn)
