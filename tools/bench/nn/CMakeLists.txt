# bcnav-bench: `bcnav-bench nn` times the CNN (firmware_like/nn) - float and int8 forward, one
# training step, the int8 refresh - and the ConvNet (forward, train_batch at several B) against
# the machine's measured FMA peak and memory bandwidth. A benchmark, not a test: it prints
# figures and never fails on speed. docs/benchmarks.md explains how to run it and what every
# figure means.
#
# Our part links bcnav_nn and the standard library only (no OpenCV, no torch). The peers - the
# same networks in OpenCV dnn and libtorch - are separate programs, built only with
# -DBCNAV_PEERS=ON (after tools/setup.sh --peers), that bcnav-bench nn runs as child processes
# so each libtorch run can get its own BLAS (LD_LIBRARY_PATH) and malloc (LD_PRELOAD).
add_executable(bcnav-bench main.cpp machine.cpp nn_bench.cpp conv_bench.cpp report.cpp
               conv_report.cpp peers.cpp)
target_link_libraries(bcnav-bench PRIVATE bcnav_nn CLI11::CLI11 Threads::Threads)
bcnav_project_target(bcnav-bench)

if(BCNAV_PEERS)
  find_package(OpenCV 4 QUIET COMPONENTS core dnn)
  # Debian's libtorch-dev ships TorchConfig.cmake in /usr/lib/<multiarch>/cmake/Torch (it pulls
  # in Caffe2Config.cmake, which wants gflags, glog and protobuf - dependencies of the package).
  find_package(Torch QUIET)
  if(NOT OpenCV_FOUND OR NOT Torch_FOUND)
    message(FATAL_ERROR "BCNAV_PEERS=ON needs OpenCV dnn and libtorch: run tools/setup.sh --peers")
  endif()
  find_library(BCNAV_PEER_JEMALLOC NAMES libjemalloc.so.2 jemalloc)
  if(NOT BCNAV_PEER_JEMALLOC)
    message(WARNING "BCNAV_PEERS: libjemalloc2 not found; the jemalloc libtorch runs will be skipped")
    set(BCNAV_PEER_JEMALLOC "")
  endif()
  if(CMAKE_LIBRARY_ARCHITECTURE)
    set(bcnav_peer_libdir "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}")
  else()
    set(bcnav_peer_libdir "/usr/lib")
  endif()

  # The framework headers are system includes (/usr/include, imported targets), so the peers
  # build with our warning flags too.
  add_executable(bcnav-bench-peer-opencv peer_opencv.cpp)
  target_link_libraries(bcnav-bench-peer-opencv PRIVATE opencv_core opencv_dnn)
  bcnav_project_target(bcnav-bench-peer-opencv)

  add_executable(bcnav-bench-peer-torch peer_torch.cpp)
  target_link_libraries(bcnav-bench-peer-torch PRIVATE ${TORCH_LIBRARIES})
  bcnav_project_target(bcnav-bench-peer-torch)

  add_executable(bcnav-bench-peer-torch-conv peer_torch_conv.cpp)
  target_link_libraries(bcnav-bench-peer-torch-conv PRIVATE ${TORCH_LIBRARIES})
  bcnav_project_target(bcnav-bench-peer-torch-conv)

  target_compile_definitions(bcnav-bench PRIVATE
    BCNAV_PEERS_BUILT=1
    BCNAV_PEER_OPENCV_EXE="$<TARGET_FILE:bcnav-bench-peer-opencv>"
    BCNAV_PEER_TORCH_EXE="$<TARGET_FILE:bcnav-bench-peer-torch>"
    BCNAV_PEER_TORCH_CONV_EXE="$<TARGET_FILE:bcnav-bench-peer-torch-conv>"
    BCNAV_PEER_LIBDIR="${bcnav_peer_libdir}"
    BCNAV_PEER_JEMALLOC="${BCNAV_PEER_JEMALLOC}")
  add_dependencies(bcnav-bench bcnav-bench-peer-opencv bcnav-bench-peer-torch
                   bcnav-bench-peer-torch-conv)
endif()
