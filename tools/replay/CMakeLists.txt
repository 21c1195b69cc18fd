# bcnav-replay: recordings (bcnav_mcap) decoded by the replay core (hal/replay: sources, CDR
# decoding, tick reconstruction, drive comparison) and published with the project's writers.
# It links no HAL board: the replay board is the controller's, this is the simulation's side.
add_executable(bcnav-replay
  main.cpp         # command line
  info.cpp         # info FILE
  timed.cpp        # dds FILE: recorded timing
  lockstep.cpp     # dds FILE --lockstep: tick by tick against a controller
  republisher.cpp) # a wire writer per topic, fed with decoded CDR
target_link_libraries(bcnav-replay PRIVATE bcnav_hal bcnav_replay_core bcnav_mcap bcnav_wire CLI11::CLI11)
bcnav_project_target(bcnav-replay)
