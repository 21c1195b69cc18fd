# Spatial cells: boundary, head direction and grid cells against hand-worked values.
bcnav_gtest(test_cells LABEL unit SOURCES test_cells.cpp LIBS bcnav_cells)
