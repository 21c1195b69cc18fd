# The simulation backend: stands in for the physical robot. May depend on Simbody, OpenCV, DDS
# (node/ only), idl/ and hal/common (the process helpers every layer shares). Nothing in
# firmware_like/ includes anything from here; in hal/ only the loopback board does, the board
# whose robot is this simulation in the controller's own process.
add_subdirectory(world)       # world model, files, textures, outline geometry
add_subdirectory(sensors)     # laser, camera
add_subdirectory(physics)     # Simbody robot
add_subdirectory(simulation)  # the three together, stepped per control period (no DDS)
add_subdirectory(node)        # the DDS node: bcnav-sim, clock modes
