# How the tools and the tests run programs (tools/common: the child process, the DDS domain
# claim) and the tests' start_program over it (tests/support). Small /bin/sh children.
if(TARGET bcnav_test_process)
  bcnav_gtest(test_process LABEL unit
    SOURCES test_child.cpp test_domain_claim.cpp test_programs.cpp
    LIBS bcnav_test_process)
endif()
