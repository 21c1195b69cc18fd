# The ConvNet: its kernels against the reference (and each of their shape-dependent paths), its
# gradients against finite differences, learning, determinism, the weights file (one test per
# kind of bad file), int8 against float, and the optimizers.
bcnav_gtest(test_nn_convnet LABEL unit TIMEOUT 300
  SOURCES test_conv_kernels.cpp test_conv_kernel_paths.cpp test_convnet.cpp
          test_convnet_weights.cpp test_optimizer.cpp
  LIBS bcnav_nn)
