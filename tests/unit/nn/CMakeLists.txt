# Unit tests of the CNN (firmware_like/nn). Every test that exercises kernels runs each ISA
# the machine has, the portable one included.
add_subdirectory(kernels)  # float kernels against the reference, finite differences per layer
add_subdirectory(int8)     # quantization, int8 reference against fast, int8 against float
add_subdirectory(network)  # the whole network: gradients, learning, weights files, determinism
add_subdirectory(convnet)  # the ConvNet: kernels, gradients, learning, weights files, int8, optimizers
