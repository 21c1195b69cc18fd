bcnav_gtest(
    test_controller LABEL unit TIMEOUT 300 SOURCES test_controller.cpp LIBS bcnav_controller)
    bcnav_gtest(test_learner LABEL unit TIMEOUT 300 SOURCES test_learner.cpp test_event_log.cpp LIBS
                    bcnav_controller)
# Learning from replay: the trainer, both learners with it, the buffer across runs, and a
# reproducible lockstep run (the loopback board runs the simulation in-process).
bcnav_gtest(test_replay_learner LABEL unit TIMEOUT 300 SOURCES test_replay_learner.cpp
            LIBS bcnav_controller bcnav_hal_loopback)
