# World model: loader, textures and their sampling, built-in worlds, top-down map.
bcnav_gtest(test_world_loader LABEL unit
  SOURCES test_world_loader.cpp test_textures.cpp test_texture_sampling.cpp test_builtin_worlds.cpp
          test_top_down_map.cpp
  LIBS bcnav_sim_world)
# The range of every number of a world, and the sensors' guards (issue 15's segfault).
bcnav_gtest(test_world_bounds LABEL unit SOURCES test_world_bounds.cpp LIBS bcnav_sim_sensors)
# The strict YAML field reader under the loader, on its own.
bcnav_gtest(test_yaml_fields LABEL unit SOURCES test_yaml_fields.cpp LIBS bcnav_sim_world)
# The world generator: 50 generated worlds, made once for all its tests (one process), checked
# with the loader, the rules of the built-in worlds and the camera.
bcnav_gtest(test_world_generator LABEL unit ONE_PROCESS
  SOURCES test_world_generator.cpp
  LIBS bcnav_sim_sensors)

# bcnav-world generate writes the files and one line per world; check and map read them.
if(TARGET bcnav-world)
  set(_gen ${CMAKE_CURRENT_BINARY_DIR}/generated_worlds)
  add_test(NAME bcnav_world.generate
           COMMAND bcnav-world generate --seed 3 --count 2 --out ${_gen} --layouts hall,corridors)
  set_tests_properties(bcnav_world.generate PROPERTIES FIXTURES_SETUP generated_worlds
    PASS_REGULAR_EXPRESSION "gen_3_0 +(hall|corridors) +[0-9.]+ x +[0-9.]+ m  walls .*spawns [4-6].*gen_3_1 ")
  add_test(NAME bcnav_world.generate_check
           COMMAND bcnav-world check ${_gen}/gen_3_0.yaml ${_gen}/gen_3_1.yaml)
  add_test(NAME bcnav_world.generate_map
           COMMAND bcnav-world map ${_gen}/gen_3_1.yaml --ppm 20 -o ${_gen}/gen_3_1.png)
  set_tests_properties(bcnav_world.generate_check bcnav_world.generate_map PROPERTIES
    FIXTURES_REQUIRED generated_worlds)
  add_test(NAME bcnav_world.generate_bad_layout
           COMMAND bcnav-world generate --seed 1 --count 1 --out ${_gen} --layouts octagon)
  set_tests_properties(bcnav_world.generate_bad_layout PROPERTIES
    PASS_REGULAR_EXPRESSION "unknown layout 'octagon'")
  set_tests_properties(bcnav_world.generate bcnav_world.generate_check bcnav_world.generate_map
                       bcnav_world.generate_bad_layout PROPERTIES LABELS unit TIMEOUT 60)
endif()
