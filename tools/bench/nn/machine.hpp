// What this machine can do at best, measured at start-up, to put the network's figures in
// proportion:
//  - the core clock, from a chain of dependent integer adds (1 cycle each on every x86-64 core
//    of the last 15 years), so "FLOP/cycle" is measured, not assumed;
//  - the FP32 peak of one core per instruction set: AVX-512 (16 independent zmm FMA chains),
//    AVX2 (12 ymm FMA chains), SSE2 (xmm mul + add chains, what portable code compiled for
//    baseline x86-64 can use at most); and the int8 peak of AVX-512 VNNI (vpdpbusd);
//  - the memory read bandwidth: passes over a 64 MB buffer, 1 and 2 threads: the floor of the
//    memory-bound parts (dense1 reads its whole weight matrix per forward).
#pragma once

#include <string>

namespace bcnav::tools::bench {

struct Peak {
  bool available = false;
  double gflops = 0;             // measured, one core (GFLOP/s, or GOP/s for int8)
  double per_cycle = 0;          // gflops / measured clock
  double nominal_per_cycle = 0;  // what the instruction mix gives at 2 vector units per core
};

struct MachineInfo {
  std::string cpu;  // model name from /proc/cpuinfo
  int hardware_threads = 0;
  double clock_ghz = 0;     // measured with the dependent add chain
  Peak avx512, avx2, sse2;  // FP32
  Peak vnni512;             // int8 multiply-adds (2 ops each), AVX-512 VNNI
  double read_gbs_1t = 0;   // memory read bandwidth, GB/s (1e9 bytes/s), median of passes
  double read_gbs_2t = 0;
  double read_gbs_1t_best = 0;
  double read_gbs_2t_best = 0;
  double buffer_mb = 64;
  double l3_mb = 0;  // last-level cache of cpu0 (sysfs), 0 if unknown
  // The peak the issue assumed: 64 FP32 FLOP/cycle/core (two 512-bit FMA units).
  static constexpr double kAssumedFlopPerCycle = 64;
  double assumed_peak_gflops() const { return kAssumedFlopPerCycle * clock_ghz; }
};

// Runs the measurements (about 2-3 s). `quick` shortens them (for tests and --reps 1).
MachineInfo measure_machine(bool quick);

}  // namespace bcnav::tools::bench
