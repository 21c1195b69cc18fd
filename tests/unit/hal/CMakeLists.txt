bcnav_gtest(test_loopback LABEL unit TIMEOUT 300
  SOURCES test_loopback.cpp
  LIBS bcnav_controller bcnav_hal_loopback)

# The DDS board's lockstep gate on its own (no middleware).
bcnav_gtest(test_tick_gate LABEL unit
  SOURCES test_tick_gate.cpp
  LIBS bcnav_hal_dds)
