add_subdirectory(world)
add_subdirectory(sensors)
add_subdirectory(physics)
add_subdirectory(node)
