# Unit tests of the outline ray casts, the laser, the camera and the world viewer.
bcnav_gtest(test_sensors LABEL unit
  SOURCES test_outline.cpp test_laser.cpp test_camera.cpp test_builtin_worlds.cpp
  LIBS bcnav_sim_sensors)

# bcnav-world on the built-in worlds: list and check load them all, view and map write PNGs,
# and a missing world is refused with exit code 1.
if(TARGET bcnav-world)
  set(_out ${CMAKE_CURRENT_BINARY_DIR})
  add_test(NAME bcnav_world.list COMMAND bcnav-world list)
  add_test(NAME bcnav_world.view
           COMMAND bcnav-world view train_open_square --spawn 1 -o ${_out}/bcnav_world_view.png)
  add_test(NAME bcnav_world.view_pose
           COMMAND bcnav-world view train_open_square --pose 3,3,90 --width 64 --height 48
                   -o ${_out}/bcnav_world_view_pose.png)
  add_test(NAME bcnav_world.map
           COMMAND bcnav-world map train_open_square --ppm 20 -o ${_out}/bcnav_world_map.png)
  add_test(NAME bcnav_world.check_missing COMMAND bcnav-world check no_such_world)
  set_tests_properties(bcnav_world.check_missing PROPERTIES WILL_FAIL TRUE)
  add_test(NAME bcnav_world.bad_pose
           COMMAND bcnav-world view train_open_square --pose 1,2 -o ${_out}/unused.png)
  set_tests_properties(bcnav_world.bad_pose PROPERTIES WILL_FAIL TRUE)
  set_tests_properties(bcnav_world.list bcnav_world.view bcnav_world.view_pose bcnav_world.map
                       bcnav_world.check_missing bcnav_world.bad_pose
                       PROPERTIES LABELS unit TIMEOUT 60)
endif()
