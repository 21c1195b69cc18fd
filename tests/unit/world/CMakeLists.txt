# World model: loader, textures, built-in worlds, top-down map.
bcnav_gtest(test_world_loader LABEL unit
  SOURCES test_world_loader.cpp test_textures.cpp test_builtin_worlds.cpp test_top_down_map.cpp
  LIBS bcnav_sim_world)
