bcnav_gtest(test_command_tracker LABEL unit
  SOURCES test_command_tracker.cpp
  LIBS bcnav_sim_commands)

bcnav_gtest(test_fault_injection LABEL unit
  SOURCES test_fault_injection.cpp
  LIBS bcnav_sim_faults)
