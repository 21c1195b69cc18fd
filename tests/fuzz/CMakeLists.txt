# Fuzz label: seeded mutation fuzzing that runs briefly in the suite; raise
# BCNAV_FUZZ_ITERATIONS to run longer.
bcnav_gtest(test_world_loader_fuzz LABEL fuzz TIMEOUT 300
  SOURCES world_loader_fuzz_test.cpp
  LIBS bcnav_sim_world)
