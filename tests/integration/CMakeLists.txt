bcnav_gtest(test_sim_lockstep LABEL integration TIMEOUT 180
  SOURCES sim_lockstep_test.cpp
  LIBS bcnav_lockstep_peer)
# The tests start bcnav-sim: build it first.
add_dependencies(test_sim_lockstep bcnav-sim)
