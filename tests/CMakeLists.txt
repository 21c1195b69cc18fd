# Every test is a CTest test with a label: unit, integration, timing, alloc or fuzz.
#   ctest -L unit         fast, hermetic, also run under ASan+UBSan
#   ctest -L integration  several processes over DDS

# bcnav_gtest(NAME LABEL label SOURCES ... LIBS ... [TIMEOUT s] [ONE_PROCESS])
# Each gtest case is its own CTest test, run in its own process; ONE_PROCESS registers the
# binary as one test instead, for suites whose SetUpTestSuite is expensive (a recorded run).
function(bcnav_gtest name)
  cmake_parse_arguments(ARG "ONE_PROCESS" "LABEL;TIMEOUT" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  bcnav_project_target(${name})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  if(ARG_ONE_PROCESS)
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES LABELS ${ARG_LABEL} TIMEOUT ${ARG_TIMEOUT}
      ENVIRONMENT "BCNAV_BIN_DIR=${CMAKE_BINARY_DIR}/bin")
    return()
  endif()
  gtest_discover_tests(${name}
    PROPERTIES LABELS ${ARG_LABEL} TIMEOUT ${ARG_TIMEOUT}
    ENVIRONMENT "BCNAV_BIN_DIR=${CMAKE_BINARY_DIR}/bin"
    DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(support)  # bcnav_test_files, bcnav_test_process
add_subdirectory(unit)
add_subdirectory(fuzz)
# The sanitizer build runs the unit label only: skip the multi-process, timing and allocation
# tests there (sanitizers interpose the allocator and slow everything down).
if(NOT BCNAV_SANITIZE)
  add_subdirectory(alloc)
  add_subdirectory(timing)
  add_subdirectory(integration)
endif()
