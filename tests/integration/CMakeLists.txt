bcnav_gtest(test_sim_lockstep LABEL integration TIMEOUT 180
  SOURCES test_sim_lockstep.cpp
  LIBS bcnav_lockstep_peer bcnav_test_process)
# The tests start bcnav-sim: build it first.
add_dependencies(test_sim_lockstep bcnav-sim)

# The DDS board against a fake simulation in the test process and against bcnav-sim.
bcnav_gtest(test_hal_dds LABEL integration TIMEOUT 180
  SOURCES test_hal_dds.cpp
  LIBS bcnav_hal_dds bcnav_wire bcnav_test_process)
add_dependencies(test_hal_dds bcnav-sim)

# The whole stack as two processes: bcnav-sim and bcnav-controller over DDS.
bcnav_gtest(test_controller_dds LABEL integration TIMEOUT 600
  SOURCES test_controller_dds.cpp
  LIBS bcnav_test_process Threads::Threads)
add_dependencies(test_controller_dds bcnav-sim bcnav-controller)

# A lockstep run recorded by bcnav-record, replayed: through the controller's replay board, and
# by bcnav-replay to an unchanged lockstep controller.
# One process: the recording is made once, in SetUpTestSuite, for all its cases.
bcnav_gtest(test_replay LABEL integration TIMEOUT 600 ONE_PROCESS
  SOURCES test_replay.cpp
  LIBS bcnav_wire bcnav_mcap bcnav_replay_core bcnav_test_process)
add_dependencies(test_replay bcnav-sim bcnav-controller bcnav-replay bcnav-record)

# bcnav-topic as a process against bcnav-sim and against topics the test publishes itself.
bcnav_gtest(test_topic_tool LABEL integration TIMEOUT 300
  SOURCES test_topic_tool.cpp
  LIBS fastrtps fastcdr bcnav_test_process)
add_dependencies(test_topic_tool bcnav-sim bcnav-topic bcnav-controller)

# bcnav-record against bcnav-sim: complete lockstep recording checked against the simulation's
# counts and decoded by Node.js (tests/js); SIGKILL recovery; topic selection; empty domain.
bcnav_gtest(test_record LABEL integration TIMEOUT 300
  SOURCES test_record.cpp
  LIBS bcnav_wire bcnav_mcap bcnav_test_process)
target_compile_definitions(test_record PRIVATE BCNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_record bcnav-sim bcnav-record bcnav-drive-script)

# bcnav-experiment end to end: the smoke protocol over the real processes, a failing child,
# and Ctrl-C.
if(TARGET bcnav-experiment)
  bcnav_gtest(test_experiment LABEL integration TIMEOUT 600
    SOURCES test_experiment.cpp
    LIBS bcnav_mcap nlohmann_json::nlohmann_json bcnav_test_process)
  add_dependencies(test_experiment bcnav-experiment bcnav-sim bcnav-controller bcnav-record)
  if(TARGET bcnav-report)
    add_dependencies(test_experiment bcnav-report)
  endif()
endif()
