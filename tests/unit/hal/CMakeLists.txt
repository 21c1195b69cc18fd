bcnav_gtest(test_loopback LABEL unit TIMEOUT 300
  SOURCES test_loopback.cpp
  LIBS bcnav_controller bcnav_hal_loopback)
