# bcnav_hal_dds: the controller's board over Fast DDS. Its public header names no DDS type, so
# bcnav_wire (and through it Fast DDS and the generated types) stays a private dependency.
add_library(bcnav_hal_dds STATIC dds_board.cpp tick_gate.cpp convert.cpp)
target_link_libraries(bcnav_hal_dds PUBLIC bcnav_hal PRIVATE bcnav_wire)
bcnav_project_target(bcnav_hal_dds)
