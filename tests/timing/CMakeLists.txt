# Timing tests measure rates against the wall clock: wide bands, run one at a time.
bcnav_gtest(test_sim_realtime LABEL timing TIMEOUT 120
  SOURCES test_sim_realtime.cpp
  LIBS bcnav_lockstep_peer bcnav_test_process)
add_dependencies(test_sim_realtime bcnav-sim)

# The control loop's fixed-rate scheduler at 100 Hz on the host clock.
bcnav_gtest(test_control_loop_timing LABEL timing TIMEOUT 60
  SOURCES test_control_loop_timing.cpp
  LIBS bcnav_control)
