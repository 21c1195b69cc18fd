bcnav_gtest(
    test_controller LABEL unit TIMEOUT 300 SOURCES test_controller.cpp LIBS bcnav_controller)
    bcnav_gtest(test_learner LABEL unit TIMEOUT 300 SOURCES test_learner.cpp test_event_log.cpp LIBS
                    bcnav_controller)
