# The whole network: gradients against finite differences, determinism across thread counts,
# online learning on a synthetic task, weights files (one test per kind of bad file).
bcnav_gtest(test_nn_network LABEL unit TIMEOUT 300
  SOURCES test_network_gradients.cpp test_network_learning.cpp test_weights_file.cpp
  LIBS bcnav_nn)
