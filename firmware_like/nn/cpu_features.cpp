#include "firmware_like/nn/cpu_features.hpp"

#include <cstdlib>
#include <cstring>

namespace bcnav::fw::nn {

bool avx2_supported() {
#if defined(__x86_64__) || defined(__i386__)
  static const bool yes = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return yes;
#else
  return false;
#endif
}

bool avx512_supported() {
#if defined(__x86_64__) || defined(__i386__)
  static const bool yes = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                          __builtin_cpu_supports("avx512vl") &&
                          __builtin_cpu_supports("avx512dq") &&
                          __builtin_cpu_supports("avx512vnni");
  return yes;
#else
  return false;
#endif
}

const char* isa_name(Isa isa) {
  switch (isa) {
    case Isa::kPortable:
      return "portable";
    case Isa::kAvx2:
      return "avx2";
    case Isa::kAvx512:
      return "avx512";
  }
  return "?";
}

Isa best_isa() {
  Isa cap = Isa::kAvx512;
  if (const char* env = std::getenv("BCNAV_NN_ISA")) {
    if (std::strcmp(env, "portable") == 0) cap = Isa::kPortable;
    if (std::strcmp(env, "avx2") == 0) cap = Isa::kAvx2;
  }
  return supported_isa(cap);
}

Isa supported_isa(Isa wanted) {
  if (wanted >= Isa::kAvx512 && avx512_supported()) return Isa::kAvx512;
  if (wanted >= Isa::kAvx2 && avx2_supported()) return Isa::kAvx2;
  return Isa::kPortable;
}

}  // namespace bcnav::fw::nn
