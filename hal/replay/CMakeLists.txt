# Replay of recorded runs.
#  bcnav_replay_core: what any replay needs, no HAL board and no participant - message sources
#    (MCAP files through bcnav_mcap, memory for tests), CDR decoding into the generated types,
#    the tick reconstruction and the drive-command comparison. bcnav-replay links this.
#  bcnav_hal_replay: the ReplayBoard (hal::Board over a recording), for bcnav-controller.
add_library(bcnav_replay_core STATIC
  message_source.cpp  # the source interface, in-memory recordings
  mcap_source.cpp     # MCAP files
  tick_assembler.cpp  # messages -> lockstep ticks
  drive_compare.cpp   # recorded vs replayed drive commands
  log_time_order.cpp  # any source read back in log-time order (timed replay)
  replay_timeline.cpp) # log time or stamps -> the timed replay's time line
target_link_libraries(bcnav_replay_core PUBLIC bcnav_msgs PRIVATE bcnav_mcap)
bcnav_project_target(bcnav_replay_core)

add_library(bcnav_hal_replay STATIC replay_board.cpp)
target_link_libraries(bcnav_hal_replay PUBLIC bcnav_hal bcnav_replay_core PRIVATE bcnav_hal_convert)
bcnav_project_target(bcnav_hal_replay)
