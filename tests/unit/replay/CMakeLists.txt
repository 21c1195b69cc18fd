# The replay core (comparison) and the replay board over in-memory recordings.
bcnav_gtest(test_replay_compare LABEL unit
  SOURCES test_drive_compare.cpp
  LIBS bcnav_replay_core)

bcnav_gtest(test_replay_board LABEL unit
  SOURCES test_replay_board.cpp
  LIBS bcnav_hal_replay)

# Replaces the global allocator (alloc_counter.cpp): its own binary, not under sanitizers.
if(NOT BCNAV_SANITIZE)
  bcnav_gtest(test_replay_board_alloc LABEL alloc
    SOURCES test_replay_board_alloc.cpp ${PROJECT_SOURCE_DIR}/tests/support/alloc_counter.cpp
    LIBS bcnav_hal_replay)
endif()

bcnav_gtest(test_replay_order LABEL unit
  SOURCES test_log_time_order.cpp
  LIBS bcnav_replay_core)

bcnav_gtest(test_replay_timeline LABEL unit
  SOURCES test_replay_timeline.cpp
  LIBS bcnav_replay_core)
