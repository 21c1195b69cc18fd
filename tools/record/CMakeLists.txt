# bcnav-record: a DDS domain's topics to MCAP (raw CDR, omgidl schemas from TypeLookup).
add_executable(bcnav-record main.cpp recorder.cpp write_queue.cpp)
target_link_libraries(bcnav-record PRIVATE bcnav_introspect bcnav_mcap bcnav_wire bcnav_hal
                      bcnav_version CLI11::CLI11 Threads::Threads)
bcnav_project_target(bcnav-record)
