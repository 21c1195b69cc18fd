# The static-allocation CNN: depends on the C++ standard library only (no Eigen, DDS, Simbody
# or OpenCV: nothing here includes them), so it can be compiled for a robot's own processor.
#
#   bcnav_nn_core     CPU feature detection, the thread pool
#   bcnav_nn_kernels  float kernels: reference, portable, AVX2, AVX-512   (kernels/)
#   bcnav_nn_int8     post-training quantization and the int8 kernels     (int8/)
#   bcnav_nn          the network: storage, forward, training, weights files
add_library(bcnav_nn_core STATIC cpu_features.cpp thread_pool.cpp)
target_link_libraries(bcnav_nn_core PUBLIC Threads::Threads)
bcnav_project_target(bcnav_nn_core)

# x86-64 gets the AVX2 and AVX-512 kernel files (float and int8), each compiled for its own ISA
# and called only after cpuid says the CPU has it; other processors build the portable kernels
# alone. BCNAV_NN_X86 is also the C++ macro (1 or 0) those libraries are compiled with.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  set(BCNAV_NN_X86 ON)
else()
  set(BCNAV_NN_X86 OFF)
endif()

add_subdirectory(kernels)
add_subdirectory(int8)

# convnet/: the ConvNet (run-time shape, minibatch training, batch norm), its kernels (the
# reference and one fast template compiled portable and, on x86-64, for AVX2 + FMA), its int8
# copy and its weights file; optimizer.cpp: SGD-Nesterov, Adam, AdamW, schedules, averaging.
set(BCNAV_NN_CONVNET_SOURCES convnet/convnet_arch.cpp convnet/convnet.cpp
    convnet/convnet_weights.cpp convnet/convnet_int8.cpp convnet/conv_kernels_reference.cpp
    convnet/conv_kernels_portable.cpp)
if(BCNAV_NN_X86)
  list(APPEND BCNAV_NN_CONVNET_SOURCES convnet/conv_kernels_avx2.cpp)
  set_source_files_properties(convnet/conv_kernels_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
endif()
add_library(bcnav_nn STATIC network.cpp model.cpp weights_file.cpp arena.cpp optimizer.cpp
            ${BCNAV_NN_CONVNET_SOURCES})
target_compile_definitions(bcnav_nn PRIVATE BCNAV_NN_X86=$<BOOL:${BCNAV_NN_X86}>)
target_link_libraries(bcnav_nn PUBLIC bcnav_nn_kernels bcnav_nn_int8 bcnav_nn_core)
bcnav_project_target(bcnav_nn)
# The network's own loops (input conversion, calibration maxima, gradient partial sums) are
# plain C++ meant to vectorise; -O2's cheap vectoriser cost model skips most of them.
target_compile_options(bcnav_nn PRIVATE -O3)
