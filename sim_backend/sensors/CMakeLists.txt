# Laser scanner and pinhole camera, both over the world outline.
add_library(bcnav_sim_sensors STATIC laser.cpp camera.cpp)
target_link_libraries(bcnav_sim_sensors PUBLIC bcnav_sim_world)
bcnav_project_target(bcnav_sim_sensors)
# The renderer's per-span loops (lighting, albedo x light) are written to vectorise; -O2's
# "very cheap" vectoriser cost model skips loops of unknown length, so optimise it fully.
set_source_files_properties(camera.cpp PROPERTIES
  COMPILE_OPTIONS "$<$<NOT:$<CONFIG:Debug>>:-O3>")
