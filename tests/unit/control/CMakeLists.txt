# Unit tests of the control core (firmware_like/control), on a fake clock: no sleeping.
bcnav_gtest(test_control_stage_stats LABEL unit SOURCES stage_stats_test.cpp LIBS bcnav_control)
bcnav_gtest(test_control_rate_loop LABEL unit SOURCES rate_loop_test.cpp LIBS bcnav_control)
bcnav_gtest(test_control_input_monitor LABEL unit SOURCES input_monitor_test.cpp
  LIBS bcnav_control)
bcnav_gtest(test_control_realtime LABEL unit SOURCES realtime_test.cpp LIBS bcnav_control)

# The per-tick functions allocate nothing (replaces the allocator: no sanitizer builds).
if(NOT BCNAV_SANITIZE)
  bcnav_gtest(test_control_alloc LABEL alloc
    SOURCES control_alloc_test.cpp ${PROJECT_SOURCE_DIR}/tests/support/alloc_counter.cpp
    LIBS bcnav_control)
endif()
