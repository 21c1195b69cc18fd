# Navigation: policies and safety layer on synthetic inputs; closed loop in the simulation.
bcnav_gtest(test_nav_policies LABEL unit SOURCES test_policies.cpp LIBS bcnav_nav)
# The closed loop uses the policy evaluator's library in tools/, which the sanitizer build
# does not make (and 8 worlds of simulated driving would take minutes under ASan).
if(TARGET bcnav_nav_eval)
  bcnav_gtest(test_nav_closed_loop LABEL unit SOURCES test_closed_loop.cpp
              LIBS bcnav_nav_eval bcnav_sim TIMEOUT 600)
endif()
