#The loopback board : the simulation in the controller's process (tests, benchmarks).
add_library(bcnav_hal_loopback STATIC loopback_board.cpp)
    target_link_libraries(bcnav_hal_loopback PUBLIC bcnav_hal bcnav_sim)
        bcnav_project_target(bcnav_hal_loopback)
