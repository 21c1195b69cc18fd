# bcnav-world: list and check world files, render a top-down map or a camera view to PNG.
add_executable(bcnav-world bcnav_world.cpp)
target_link_libraries(bcnav-world PRIVATE bcnav_sim_sensors CLI11::CLI11 opencv_imgcodecs)
bcnav_project_target(bcnav-world)
