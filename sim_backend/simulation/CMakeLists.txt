# The whole simulated robot in-process (world + physics + sensors), without DDS.
add_library(bcnav_sim STATIC simulation.cpp)
target_link_libraries(bcnav_sim PUBLIC bcnav_sim_sensors bcnav_sim_physics)
bcnav_project_target(bcnav_sim)
