# The experiment's plan (tools/experiment/protocol.cpp): pure, no processes.
if(TARGET bcnav_experiment_plan)
  bcnav_gtest(test_experiment_plan LABEL unit
    SOURCES protocol_test.cpp
    LIBS bcnav_experiment_plan)
endif()
