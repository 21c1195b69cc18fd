# bcnav-controller: the composition root. The only place that picks a board, so the only
# controller code that links DDS (bcnav_hal_dds), the simulation (bcnav_hal_loopback) or a
# recording (bcnav_hal_replay).
add_executable(bcnav-controller main.cpp options.cpp console.cpp boards.cpp)
target_link_libraries(bcnav-controller PRIVATE bcnav_controller bcnav_hal_dds bcnav_hal_loopback
                      bcnav_hal_replay CLI11::CLI11)
bcnav_project_target(bcnav-controller)
