# The simulation backend: stands in for the physical robot. May depend on Simbody, OpenCV and
# DDS; nothing in firmware_like/ or hal/ may include anything from here.
add_subdirectory(world)       # world model, files, textures, outline geometry
add_subdirectory(sensors)     # laser, camera
add_subdirectory(physics)     # Simbody robot
add_subdirectory(simulation)  # the three together, stepped per control period (no DDS)
add_subdirectory(node)        # the DDS node: bcnav-sim, clock modes
