# World model, world files, textures and the shared 2D outline geometry.
add_library(bcnav_sim_world STATIC
  world.cpp
  texture.cpp
  world_loader.cpp
  outline.cpp
  top_down_map.cpp
)
target_include_directories(bcnav_sim_world PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(bcnav_sim_world PUBLIC Eigen3::Eigen opencv_core opencv_imgproc opencv_imgcodecs
                                      PRIVATE yaml-cpp)
target_compile_definitions(bcnav_sim_world PUBLIC
  BCNAV_WORLDS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../worlds")
bcnav_project_target(bcnav_sim_world)
# Procedural textures must give the same bytes everywhere: no fused multiply-add contraction.
set_source_files_properties(texture.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
