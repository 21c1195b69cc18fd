# How the tools and the tests run programs (tools/common: the child process, the DDS domain
# claim) and the tests' ChildProcess over it (tests/support). Small /bin/sh children.
if(TARGET bcnav_test_process)
  bcnav_gtest(test_process LABEL unit
    SOURCES child_test.cpp domain_claim_test.cpp test_child_process_test.cpp
    LIBS bcnav_test_process)
endif()
