// Picks the int8 kernel table for an Isa (capped by what the CPU runs). Without the x86 kernel
// files (BCNAV_NN_X86 0) the AVX2 / AVX-512 tables are the portable one.
#include "firmware_like/nn/cpu_features.hpp"
#include "firmware_like/nn/int8/int8_kernels.hpp"

namespace bcnav::fw::nn::int8k {

#if !BCNAV_NN_X86
const Int8Kernels& int8_kernels_avx2() {
  return int8_kernels_portable();
}
const Int8Kernels& int8_kernels_avx512() {
  return int8_kernels_portable();
}
#endif

const Int8Kernels& int8_kernels(Isa isa) {
  switch (supported_isa(isa)) {
    case Isa::kAvx512:
      return int8_kernels_avx512();
    case Isa::kAvx2:
      return int8_kernels_avx2();
    case Isa::kPortable:
      break;
  }
  return int8_kernels_portable();
}

}  // namespace bcnav::fw::nn::int8k
