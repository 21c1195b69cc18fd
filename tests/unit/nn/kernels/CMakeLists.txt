# The float kernels: every ISA the machine has against the reference (random data, awkward
# shapes), split invariance (bit-identical results however a range is split), finite-difference
# checks of each backward kernel against its forward, and hand-worked SGD values.
bcnav_gtest(test_nn_float_kernels LABEL unit
  SOURCES test_float_kernels.cpp test_float_kernels_split.cpp test_float_kernels_gradients.cpp
  LIBS bcnav_nn_kernels)
