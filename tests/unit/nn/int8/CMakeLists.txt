# The int8 path: requantization arithmetic, kernels of every ISA, fast vs reference forward,
# int8 vs float.
bcnav_gtest(test_nn_int8 LABEL unit TIMEOUT 600 SOURCES test_int8.cpp LIBS bcnav_nn_int8)

# The paper's network on rendered camera frames: int8 against float after a short training.
if(TARGET bcnav_nn AND TARGET bcnav_sim_sensors)
  bcnav_gtest(test_nn_int8_camera LABEL unit TIMEOUT 600 SOURCES test_int8_camera.cpp
    LIBS bcnav_nn bcnav_sim_sensors)
endif()
