# bcnav_cells: the spatial cells (labels). Standard library and hal/types.hpp only.
add_library(bcnav_cells STATIC cell_kind.cpp boundary.cpp front_cells.cpp place.cpp labels.cpp)
target_link_libraries(bcnav_cells PUBLIC bcnav_hal)
bcnav_project_target(bcnav_cells)
