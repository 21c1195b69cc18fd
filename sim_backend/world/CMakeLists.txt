# World model, world files, textures and the shared 2D outline geometry.
add_library(bcnav_sim_world STATIC
  world.cpp
  texture.cpp
  texture_sampling.cpp       # the tile on a surface, mip pyramids, the taps
  world_loader.cpp
  yaml_fields.cpp            # world files: typed YAML fields, errors naming file and line
  outline.cpp
  top_down_map.cpp
  world_rules.cpp            # the 2 m gap and spawn clearance rules
  world_layouts.cpp          # generated worlds: floor plans
  world_generator.cpp        # generated worlds: textures, lights, spawns, the file, the checks
  generated_world_files.cpp  # generated worlds: a set written to a folder
)
target_link_libraries(bcnav_sim_world PUBLIC Eigen3::Eigen opencv_core opencv_imgproc opencv_imgcodecs
                                      PRIVATE yaml-cpp)
target_compile_definitions(bcnav_sim_world PUBLIC
  BCNAV_WORLDS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../worlds")
bcnav_project_target(bcnav_sim_world)
# Procedural textures must give the same bytes everywhere: no fused multiply-add contraction.
# The same holds for the world generator's decisions (a seed gives the same world everywhere).
set_source_files_properties(texture.cpp world_layouts.cpp world_generator.cpp
                            PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
