// What the CPU this runs on can execute, asked once (cpuid via the compiler's builtins).
// BCNAV_NN_ISA=portable|avx2|avx512 in the environment caps the choice, so every path can be
// run on one machine.
#pragma once

namespace bcnav::fw::nn {

enum class Isa { kPortable = 0, kAvx2 = 1, kAvx512 = 2 };

bool avx2_supported();    // AVX2 + FMA
bool avx512_supported();  // AVX-512 F, BW, VL, DQ and VNNI
// The best ISA supported, capped by BCNAV_NN_ISA if set.
Isa best_isa();
// `wanted` if this CPU runs it, else the best one below it.
Isa supported_isa(Isa wanted);
const char* isa_name(Isa isa);

}  // namespace bcnav::fw::nn
