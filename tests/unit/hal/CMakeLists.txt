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

# The wire conversions of the DDS and replay boards, on reused message objects.
bcnav_gtest(test_convert LABEL unit
  SOURCES test_convert.cpp
  LIBS bcnav_hal_convert)

# Latest<T> and the Notifier with a real producer and consumer thread: whole frames, in order,
# the newest never lost, no lost wake-up (label tsan: the ThreadSanitizer pass runs it).
bcnav_gtest(test_latest_stress LABEL unit tsan
  SOURCES test_latest_stress.cpp
  LIBS bcnav_hal)

# The DDS board's listener-to-loop and loop-to-sender hand-overs under load, against a fake
# simulation in this process on a claimed DDS domain (label integration: it needs the host's
# network stack; tsan: the ThreadSanitizer build runs it, with tools/common for the claim).
if(TARGET bcnav_test_process)
  bcnav_gtest(test_dds_board_stress LABEL integration tsan TIMEOUT 300
    SOURCES test_dds_board_stress.cpp
    LIBS bcnav_hal_dds bcnav_wire bcnav_test_process)
endif()
