# Physics: the Simbody robot (drive limits, wall contact, no tunnelling, determinism).
bcnav_gtest(test_physics LABEL unit SOURCES test_physics.cpp LIBS bcnav_sim_physics TIMEOUT 300)
