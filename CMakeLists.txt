cmake_minimum_required(VERSION 3.25)
project(bcnav VERSION 0.1.0 LANGUAGES CXX)

# ---------------------------------------------------------------------------
# Options
# ---------------------------------------------------------------------------
option(BCNAV_SANITIZE   "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(BCNAV_BENCHMARKS "Build the benchmark programs (Google Benchmark)"          ON)
option(BCNAV_TESTS      "Build the test suite (GoogleTest, CTest)"                  ON)
option(BCNAV_PEERS      "Benchmark peers: the CNN in libtorch and OpenCV dnn (tools/setup.sh --peers)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

if(BCNAV_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---------------------------------------------------------------------------
# Dependencies: all from Debian packages (tools/setup.sh installs them)
# ---------------------------------------------------------------------------
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Simbody REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)

# Warnings are errors for the project's own code; generated and third-party code is exempt.
function(bcnav_project_target target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                         -Wno-sign-conversion -Werror)
endfunction()

# ---------------------------------------------------------------------------
# The parts (see docs/architecture.md)
# ---------------------------------------------------------------------------
add_subdirectory(idl)
add_subdirectory(hal)
add_subdirectory(firmware_like)
add_subdirectory(sim_backend)
if(NOT BCNAV_SANITIZE)
  add_subdirectory(tools)
endif()

if(BCNAV_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
