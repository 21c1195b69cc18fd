# bcnav-topic: `ros2 topic` for bcnav's DDS domain (list, echo, hz, bw, info), on bcnav_introspect.
add_executable(bcnav-topic
  main.cpp    # command line
  common.cpp  # signals, timeouts, waiting for a topic
  list.cpp
  echo.cpp
  rate.cpp    # hz and bw
  info.cpp)
target_link_libraries(bcnav-topic PRIVATE bcnav_introspect bcnav_hal CLI11::CLI11)
bcnav_project_target(bcnav-topic)
install(TARGETS bcnav-topic RUNTIME DESTINATION bin)
