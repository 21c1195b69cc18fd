// Picks the fastest kernel table the CPU supports, once (best_isa() honours BCNAV_NN_ISA).
// Without the x86 kernel files (BCNAV_NN_X86 0) the AVX2 / AVX-512 tables are the portable one.
#include "firmware_like/nn/cpu_features.hpp"
#include "firmware_like/nn/kernels/float_kernels.hpp"

namespace bcnav::fw::nn {

#if !BCNAV_NN_X86
const FloatKernels& float_kernels_avx2() {
  return float_kernels_portable();
}
const FloatKernels& float_kernels_avx512() {
  return float_kernels_portable();
}
#endif

const FloatKernels& float_kernels_for(Isa isa) {
  switch (supported_isa(isa)) {
    case Isa::kAvx512:
      return float_kernels_avx512();
    case Isa::kAvx2:
      return float_kernels_avx2();
    case Isa::kPortable:
      break;
  }
  return float_kernels_portable();
}

const FloatKernels& float_kernels_best() {
  static const FloatKernels& best = float_kernels_for(best_isa());
  return best;
}

}  // namespace bcnav::fw::nn
