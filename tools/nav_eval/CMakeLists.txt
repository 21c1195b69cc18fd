# bcnav-nav-eval: closed-loop comparison of the navigation policies in the simulation.
# bcnav_nav_eval is the run itself, shared with the nav closed-loop unit test.
add_library(bcnav_nav_eval STATIC closed_loop.cpp)
target_link_libraries(bcnav_nav_eval PUBLIC bcnav_nav bcnav_cells PRIVATE bcnav_sim)
bcnav_project_target(bcnav_nav_eval)

add_executable(bcnav-nav-eval bcnav_nav_eval.cpp)
target_link_libraries(bcnav-nav-eval PRIVATE bcnav_nav_eval bcnav_sim CLI11::CLI11)
bcnav_project_target(bcnav-nav-eval)
