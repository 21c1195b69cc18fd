bcnav_gtest(test_loopback LABEL unit TIMEOUT 300
  SOURCES test_loopback.cpp
  LIBS bcnav_controller bcnav_hal_loopback)

# The lockstep rules on their own (no middleware): the DDS board's tick gate, and the
# answer-repeat rule of the board and the lockstep test peer.
bcnav_gtest(test_tick_gate LABEL unit
  SOURCES test_tick_gate.cpp
  LIBS bcnav_lockstep_rules)

bcnav_gtest(test_answer_repeat LABEL unit
  SOURCES test_answer_repeat.cpp
  LIBS bcnav_lockstep_rules)
