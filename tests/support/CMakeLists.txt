# What the tests share (headers of tests/support that need no object code stay headers).
#
# bcnav_test_files: temp_path() and the test process's folder, removed at exit when every test
# passed, kept when one failed. For any gtest binary.
add_library(bcnav_test_files STATIC temp_files.cpp)
target_link_libraries(bcnav_test_files PUBLIC GTest::gtest)
bcnav_project_target(bcnav_test_files)

# bcnav_test_process: the tests that run bcnav's programs - start_program() as tools/common's
# Child, test_domain() over its domain claim, bin_dir(), reading the children's output. Not in
# the sanitizer build, which has no tools/.
if(TARGET bcnav_process)
  add_library(bcnav_test_process STATIC programs.cpp)
  target_link_libraries(bcnav_test_process PUBLIC bcnav_process bcnav_test_files)
  bcnav_project_target(bcnav_test_process)
endif()
