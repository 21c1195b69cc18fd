# bcnav_nav: the navigation policies and the safety layer. Standard library, hal/types.hpp and
# bcnav_cells only; every step() is allocation-free and clock-free (tick-driven).
add_library(bcnav_nav STATIC scan_geometry.cpp laser_policy.cpp cnn_paper_policy.cpp
                             clearance_policy.cpp blind_policy.cpp safety_layer.cpp)
target_link_libraries(bcnav_nav PUBLIC bcnav_cells bcnav_hal)
bcnav_project_target(bcnav_nav)
