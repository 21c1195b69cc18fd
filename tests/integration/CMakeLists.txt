bcnav_gtest(test_sim_lockstep LABEL integration TIMEOUT 180
  SOURCES sim_lockstep_test.cpp
  LIBS bcnav_lockstep_peer)
# The tests start bcnav-sim: build it first.
add_dependencies(test_sim_lockstep bcnav-sim)

# The DDS board against a fake simulation in the test process and against bcnav-sim.
bcnav_gtest(test_hal_dds LABEL integration TIMEOUT 180
  SOURCES hal_dds_test.cpp
  LIBS bcnav_hal_dds bcnav_wire)
add_dependencies(test_hal_dds bcnav-sim)

# The whole stack as two processes: bcnav-sim and bcnav-controller over DDS.
bcnav_gtest(test_controller_dds LABEL integration TIMEOUT 600
  SOURCES controller_dds_test.cpp
  LIBS Threads::Threads)
add_dependencies(test_controller_dds bcnav-sim bcnav-controller)
