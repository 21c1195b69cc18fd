bcnav_gtest(test_command_tracker LABEL unit
  SOURCES command_tracker_test.cpp
  LIBS bcnav_sim_commands)
