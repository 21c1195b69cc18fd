# Navigation: policies and safety layer on synthetic inputs; closed loop in the simulation.
bcnav_gtest(test_nav_policies LABEL unit SOURCES test_policies.cpp LIBS bcnav_nav)
bcnav_gtest(test_nav_closed_loop LABEL unit SOURCES test_closed_loop.cpp
            LIBS bcnav_nav_eval bcnav_sim TIMEOUT 600)
