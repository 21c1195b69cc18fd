# The float kernels: reference (the definition of correctness), portable (blocked C++), and on
# x86-64 AVX2 and AVX-512 files each compiled for its own ISA, used only after cpuid says so.
set(BCNAV_NN_KERNEL_SOURCES reference.cpp portable.cpp dispatch.cpp)
if(BCNAV_NN_X86)
  list(APPEND BCNAV_NN_KERNEL_SOURCES avx2.cpp avx512.cpp)
  set_source_files_properties(avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
  set_source_files_properties(avx512.cpp PROPERTIES COMPILE_OPTIONS
    "-mavx512f;-mavx512bw;-mavx512vl;-mavx512dq;-mavx512vnni;-mfma")
endif()

add_library(bcnav_nn_kernels STATIC ${BCNAV_NN_KERNEL_SOURCES})
target_link_libraries(bcnav_nn_kernels PUBLIC bcnav_nn_core)
target_compile_definitions(bcnav_nn_kernels PRIVATE BCNAV_NN_X86=$<BOOL:${BCNAV_NN_X86}>)
# -ffp-contract=off: a*b+c is never fused behind our back, so every lane, tail and tile rounds
# the same way (explicit fma intrinsics are still fused).
target_compile_options(bcnav_nn_kernels PRIVATE -O3 -ffp-contract=off)
bcnav_project_target(bcnav_nn_kernels)
