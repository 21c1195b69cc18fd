# Fuzz label: seeded mutation fuzzing that runs briefly in the suite; raise
# BCNAV_FUZZ_ITERATIONS to run longer.
bcnav_gtest(test_world_loader_fuzz LABEL fuzz TIMEOUT 300
  SOURCES world_loader_fuzz_test.cpp
  LIBS bcnav_sim_world)

# The weights-file loader: damaged files (bytes, header fields with a valid header checksum,
# payload values with a valid payload checksum, lengths) load or are refused with a
# WeightsError, and a refused file never changes the network.
bcnav_gtest(test_weights_file_fuzz LABEL fuzz TIMEOUT 300
  SOURCES weights_file_fuzz_test.cpp
  LIBS bcnav_nn)
