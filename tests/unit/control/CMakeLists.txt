# Unit tests of the control core (firmware_like/control), on a fake clock: no sleeping.
bcnav_gtest(test_control_stage_stats LABEL unit SOURCES test_stage_stats.cpp LIBS bcnav_control)
bcnav_gtest(test_control_rate_loop LABEL unit SOURCES test_rate_loop.cpp LIBS bcnav_control)
bcnav_gtest(test_control_input_monitor LABEL unit SOURCES test_input_monitor.cpp
  LIBS bcnav_control)
bcnav_gtest(test_control_realtime LABEL unit tsan SOURCES test_realtime.cpp LIBS bcnav_control)
bcnav_gtest(test_control_packed_rows LABEL unit SOURCES test_packed_rows.cpp LIBS bcnav_control)

# The per-tick functions allocate nothing (replaces the allocator: no sanitizer builds).
if(NOT BCNAV_SANITIZE)
  bcnav_gtest(test_control_alloc LABEL alloc
    SOURCES test_control_alloc.cpp ${PROJECT_SOURCE_DIR}/tests/support/alloc_counter.cpp
    LIBS bcnav_control)
endif()

# The whole controller (bcnav_controller): the tick pipeline on a fake board, the learners, the
# event log.
bcnav_gtest(test_controller LABEL unit TIMEOUT 300 SOURCES test_controller.cpp
            LIBS bcnav_controller)
bcnav_gtest(test_learner LABEL unit tsan TIMEOUT 300 SOURCES test_learner.cpp test_event_log.cpp
            LIBS bcnav_controller)
# Learning from replay: the trainer, both learners with it, the buffer across runs, and a
# reproducible lockstep run (the loopback board runs the simulation in-process).
bcnav_gtest(test_replay_learner LABEL unit tsan TIMEOUT 300 SOURCES test_replay_learner.cpp
            LIBS bcnav_controller bcnav_hal_loopback)
# The event log's ring with its producer and its writer thread at full load (label tsan: the
# ThreadSanitizer pass runs it).
bcnav_gtest(test_event_log_stress LABEL unit tsan SOURCES test_event_log_stress.cpp
            LIBS bcnav_controller bcnav_test_files)
