# Post-training int8 quantization of the CNN and its int8 kernels: the reference forward pass
# (plain loops, the definition), and the fast kernels written once (int8_kernels_impl.inl) and
# compiled portable and, on x86-64, for AVX2 and AVX-512 VNNI, each file with its own flags and
# called only after cpuid says the CPU has the ISA. -ffp-contract=off keeps the weight
# quantization (a multiply then rounding) bit-identical to the portable code.
set(BCNAV_NN_INT8_SOURCES int8_network.cpp int8_reference.cpp int8_kernels_portable.cpp
    int8_kernels_dispatch.cpp)
if(BCNAV_NN_X86)
  list(APPEND BCNAV_NN_INT8_SOURCES int8_kernels_avx2.cpp int8_kernels_avx512.cpp)
  set_source_files_properties(int8_kernels_avx2.cpp PROPERTIES
    COMPILE_OPTIONS "-mavx2;-mfma;-ffp-contract=off")
  set_source_files_properties(int8_kernels_avx512.cpp PROPERTIES
    COMPILE_OPTIONS "-mavx512f;-mavx512bw;-mavx512vl;-mavx512dq;-mavx512vnni;-ffp-contract=off")
endif()
add_library(bcnav_nn_int8 STATIC ${BCNAV_NN_INT8_SOURCES})
target_compile_definitions(bcnav_nn_int8 PRIVATE BCNAV_NN_X86=$<BOOL:${BCNAV_NN_X86}>)
target_link_libraries(bcnav_nn_int8 PUBLIC bcnav_nn_core bcnav_nn_kernels)
target_compile_options(bcnav_nn_int8 PRIVATE -O3)
bcnav_project_target(bcnav_nn_int8)
