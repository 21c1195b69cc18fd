# The learner's data: augmentation (each operation's effect, determinism, in place) and the
# replay buffer (ring and reservoir rules, the file and every way it can be damaged).
bcnav_gtest(test_augment LABEL unit SOURCES test_augment.cpp LIBS bcnav_learn)
bcnav_gtest(test_replay_buffer LABEL unit SOURCES test_replay_buffer.cpp
  LIBS bcnav_learn bcnav_test_files)
