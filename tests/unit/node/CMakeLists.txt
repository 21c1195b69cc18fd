bcnav_gtest(test_command_tracker LABEL unit
  SOURCES test_command_tracker.cpp
  LIBS bcnav_sim_commands)
