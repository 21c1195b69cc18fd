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

# Real SIGKILLs of bcnav-sim and bcnav-controller (real time and lockstep), once and 20 times
# each: the survivor stops or holds the robot, follows a new peer, and what the killed processes
# leave in /dev/shm is counted (figures printed with "[peer-faults]").
bcnav_gtest(test_peer_faults LABEL integration TIMEOUT 240
  SOURCES test_peer_faults.cpp
  LIBS bcnav_wire bcnav_hal bcnav_test_process)
add_dependencies(test_peer_faults bcnav-sim bcnav-controller)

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
  LIBS bcnav_wire bcnav_test_process)
add_dependencies(test_topic_tool bcnav-sim bcnav-topic bcnav-controller)

# bcnav-record against bcnav-sim: complete lockstep recording checked against the simulation's
# counts and decoded by Node.js (tests/js); SIGKILL recovery; a full disk
# (an 8 MiB tmpfs, skipped where mount is not permitted); topic selection; empty domain.
bcnav_gtest(test_record LABEL integration TIMEOUT 300
  SOURCES test_record.cpp
  LIBS bcnav_wire bcnav_mcap bcnav_test_process)
target_compile_definitions(test_record PRIVATE BCNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_record bcnav-sim bcnav-record bcnav-drive-script)

# bcnav-sim and bcnav-controller on two hosts (network namespaces joined by a veth pair): a cut
# link stops the robot, a restored one lets it drive on. Skipped without root / CAP_NET_ADMIN.
bcnav_gtest(test_two_hosts LABEL integration TIMEOUT 300
  SOURCES test_two_hosts.cpp
  LIBS bcnav_hal bcnav_test_process)
add_dependencies(test_two_hosts bcnav-sim bcnav-controller)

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

# DDS-Security (--secure DIR) over the real programs: intruders neither see nor drive, the
# read-only inspector echoes but cannot drive, a secure recording replays, the smoke experiment
# passes secure, and the cost of security on tick rate and camera latency (printed).
if(TARGET bcnav-experiment)
  bcnav_gtest(test_security LABEL integration TIMEOUT 900
    SOURCES test_security.cpp
    LIBS bcnav_wire bcnav_hal nlohmann_json::nlohmann_json bcnav_test_process)
  target_compile_definitions(test_security PRIVATE BCNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_security bcnav-sim bcnav-controller bcnav-record bcnav-replay bcnav-topic
                   bcnav-experiment)
endif()

# A lossy, late wire: bcnav-sim's fault injection (0, 10, 30 % dropped; 300 ms late) against
# bcnav-controller in real time: rate, counted losses, no driving on stale data, latency printed.
bcnav_gtest(test_lossy_wire LABEL integration TIMEOUT 300
  SOURCES test_lossy_wire.cpp
  LIBS bcnav_hal_dds bcnav_wire bcnav_test_process Threads::Threads)
add_dependencies(test_lossy_wire bcnav-sim bcnav-controller)
