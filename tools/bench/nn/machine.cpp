#include "tools/bench/nn/machine.hpp"

#include <algorithm>
#include <barrier>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <thread>
#include <vector>

#if defined(__x86_64__)
#include <immintrin.h>
#define BCNAV_BENCH_X86 1
#else
#define BCNAV_BENCH_X86 0
#endif

namespace bcnav::tools::bench {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(colon + 2);
    }
  }
  return "unknown";
}

// Size in MB of cpu0's largest cache level (sysfs "32768K"), 0 if unknown.
double last_level_cache_mb() {
  double best = 0;
  for (int i = 0; i < 8; ++i) {
    std::ifstream in("/sys/devices/system/cpu/cpu0/cache/index" + std::to_string(i) + "/size");
    std::string v;
    if (!(in >> v) || v.empty()) continue;
    double x = std::atof(v.c_str());
    if (v.back() == 'K') x /= 1024;
    best = std::max(best, x);
  }
  return best;
}

// Cycles per second: a chain of 64 dependent register adds per iteration (each needs the result
// of the one before, 1 cycle latency); the loop counter runs on its own chain alongside.
double clock_hz(double seconds) {
#if BCNAV_BENCH_X86
  std::uint64_t iters = 1 << 16;
  double best = 0;
  const auto start = Clock::now();
  while (seconds_since(start) < seconds) {
    std::uint64_t x = 0, n = iters;
    const std::uint64_t one = 1;
    const auto t0 = Clock::now();
    asm volatile(
        ".p2align 4\n"
        "1:\n"
        ".rept 64\n"
        "add %[one], %[x]\n"
        ".endr\n"
        "dec %[n]\n"
        "jnz 1b\n"
        : [x] "+r"(x), [n] "+r"(n)
        : [one] "r"(one)
        : "cc");
    const double t = seconds_since(t0);
    if (t < 0.005) {
      iters *= 2;
      continue;
    }
    best = std::max(best, double(iters) * 64 / t);
  }
  return best;
#else
  (void)seconds;
  return 0;
#endif
}

// Runs body(iterations) (which performs `flop_per_iter` * iterations operations) for about
// `seconds`, in slices of >= 20 ms; returns the best slice's operations per second.
template <class Body>
double best_rate(double seconds, double flop_per_iter, Body&& body) {
  std::uint64_t iters = 1 << 12;
  double best = 0;
  const auto start = Clock::now();
  while (seconds_since(start) < seconds) {
    const auto t0 = Clock::now();
    body(iters);
    const double t = seconds_since(t0);
    if (t < 0.02) {
      iters *= 2;
      continue;
    }
    best = std::max(best, double(iters) * flop_per_iter / t);
  }
  return best;
}

volatile float g_sink_f = 0;
volatile int g_sink_i = 0;

#if BCNAV_BENCH_X86
// 16 independent FMA chains on zmm registers: 16 x 16 lanes x 2 FLOP per iteration.
__attribute__((target("avx512f"), noinline)) void fma512(std::uint64_t iters) {
  const __m512 m = _mm512_set1_ps(0.999999f), a = _mm512_set1_ps(1e-7f);
  __m512 c0 = _mm512_set1_ps(0.0f), c1 = _mm512_set1_ps(0.1f), c2 = _mm512_set1_ps(0.2f),
         c3 = _mm512_set1_ps(0.3f), c4 = _mm512_set1_ps(0.4f), c5 = _mm512_set1_ps(0.5f),
         c6 = _mm512_set1_ps(0.6f), c7 = _mm512_set1_ps(0.7f), c8 = _mm512_set1_ps(0.8f),
         c9 = _mm512_set1_ps(0.9f), c10 = _mm512_set1_ps(1.0f), c11 = _mm512_set1_ps(1.1f),
         c12 = _mm512_set1_ps(1.2f), c13 = _mm512_set1_ps(1.3f), c14 = _mm512_set1_ps(1.4f),
         c15 = _mm512_set1_ps(1.5f);
  for (std::uint64_t i = 0; i < iters; ++i) {
    c0 = _mm512_fmadd_ps(c0, m, a);
    c1 = _mm512_fmadd_ps(c1, m, a);
    c2 = _mm512_fmadd_ps(c2, m, a);
    c3 = _mm512_fmadd_ps(c3, m, a);
    c4 = _mm512_fmadd_ps(c4, m, a);
    c5 = _mm512_fmadd_ps(c5, m, a);
    c6 = _mm512_fmadd_ps(c6, m, a);
    c7 = _mm512_fmadd_ps(c7, m, a);
    c8 = _mm512_fmadd_ps(c8, m, a);
    c9 = _mm512_fmadd_ps(c9, m, a);
    c10 = _mm512_fmadd_ps(c10, m, a);
    c11 = _mm512_fmadd_ps(c11, m, a);
    c12 = _mm512_fmadd_ps(c12, m, a);
    c13 = _mm512_fmadd_ps(c13, m, a);
    c14 = _mm512_fmadd_ps(c14, m, a);
    c15 = _mm512_fmadd_ps(c15, m, a);
  }
  const __m512 s =
      _mm512_add_ps(_mm512_add_ps(_mm512_add_ps(_mm512_add_ps(c0, c1), _mm512_add_ps(c2, c3)),
                                  _mm512_add_ps(_mm512_add_ps(c4, c5), _mm512_add_ps(c6, c7))),
                    _mm512_add_ps(_mm512_add_ps(_mm512_add_ps(c8, c9), _mm512_add_ps(c10, c11)),
                                  _mm512_add_ps(_mm512_add_ps(c12, c13), _mm512_add_ps(c14, c15))));
  alignas(64) float out[16];  // (not _mm512_reduce_add_ps: GCC 12 -Wuninitialized false positive)
  _mm512_store_ps(out, s);
  g_sink_f = out[0] + out[15];
}

// 12 independent FMA chains on ymm registers: 12 x 8 lanes x 2 FLOP per iteration.
__attribute__((target("avx2,fma"), noinline)) void fma256(std::uint64_t iters) {
  const __m256 m = _mm256_set1_ps(0.999999f), a = _mm256_set1_ps(1e-7f);
  __m256 c0 = _mm256_set1_ps(0.0f), c1 = _mm256_set1_ps(0.1f), c2 = _mm256_set1_ps(0.2f),
         c3 = _mm256_set1_ps(0.3f), c4 = _mm256_set1_ps(0.4f), c5 = _mm256_set1_ps(0.5f),
         c6 = _mm256_set1_ps(0.6f), c7 = _mm256_set1_ps(0.7f), c8 = _mm256_set1_ps(0.8f),
         c9 = _mm256_set1_ps(0.9f), c10 = _mm256_set1_ps(1.0f), c11 = _mm256_set1_ps(1.1f);
  for (std::uint64_t i = 0; i < iters; ++i) {
    c0 = _mm256_fmadd_ps(c0, m, a);
    c1 = _mm256_fmadd_ps(c1, m, a);
    c2 = _mm256_fmadd_ps(c2, m, a);
    c3 = _mm256_fmadd_ps(c3, m, a);
    c4 = _mm256_fmadd_ps(c4, m, a);
    c5 = _mm256_fmadd_ps(c5, m, a);
    c6 = _mm256_fmadd_ps(c6, m, a);
    c7 = _mm256_fmadd_ps(c7, m, a);
    c8 = _mm256_fmadd_ps(c8, m, a);
    c9 = _mm256_fmadd_ps(c9, m, a);
    c10 = _mm256_fmadd_ps(c10, m, a);
    c11 = _mm256_fmadd_ps(c11, m, a);
  }
  const __m256 s =
      _mm256_add_ps(_mm256_add_ps(_mm256_add_ps(_mm256_add_ps(c0, c1), _mm256_add_ps(c2, c3)),
                                  _mm256_add_ps(_mm256_add_ps(c4, c5), _mm256_add_ps(c6, c7))),
                    _mm256_add_ps(_mm256_add_ps(c8, c9), _mm256_add_ps(c10, c11)));
  alignas(32) float out[8];
  _mm256_store_ps(out, s);
  g_sink_f = out[0] + out[7];
}

// 8 independent mul-then-add chains on xmm registers (SSE2 has no FMA): 8 x 4 lanes x 2 FLOP
// per iteration.
__attribute__((noinline)) void muladd128(std::uint64_t iters) {
  const __m128 m = _mm_set1_ps(0.999999f), a = _mm_set1_ps(1e-7f);
  __m128 c[8];
  for (int k = 0; k < 8; ++k) c[k] = _mm_set1_ps(0.1f * float(k));
  for (std::uint64_t i = 0; i < iters; ++i) {
#pragma GCC unroll 8
    for (int k = 0; k < 8; ++k) c[k] = _mm_add_ps(_mm_mul_ps(c[k], m), a);
  }
  __m128 s = c[0];
  for (int k = 1; k < 8; ++k) s = _mm_add_ps(s, c[k]);
  alignas(16) float out[4];
  _mm_store_ps(out, s);
  g_sink_f = out[0] + out[3];
}

// 16 independent vpdpbusd chains: 16 x 64 int8 multiply-adds x 2 ops per iteration.
__attribute__((target("avx512f,avx512vnni"), noinline)) void vnni512(std::uint64_t iters) {
  const __m512i u = _mm512_set1_epi8(3), s = _mm512_set1_epi8(-2);
  __m512i c[16];
  for (int k = 0; k < 16; ++k) c[k] = _mm512_set1_epi32(k);
  for (std::uint64_t i = 0; i < iters; ++i) {
#pragma GCC unroll 16
    for (int k = 0; k < 16; ++k) c[k] = _mm512_dpbusd_epi32(c[k], u, s);
  }
  __m512i acc = c[0];
  for (int k = 1; k < 16; ++k) acc = _mm512_add_epi32(acc, c[k]);
  alignas(64) int out[16];
  _mm512_store_si512(out, acc);
  g_sink_i = out[0] + out[15];
}

__attribute__((target("avx2"))) double sum_avx2(const float* p, std::size_t n) {
  __m256 a0 = _mm256_setzero_ps(), a1 = a0, a2 = a0, a3 = a0;
  for (std::size_t i = 0; i + 32 <= n; i += 32) {
    a0 = _mm256_add_ps(a0, _mm256_load_ps(p + i));
    a1 = _mm256_add_ps(a1, _mm256_load_ps(p + i + 8));
    a2 = _mm256_add_ps(a2, _mm256_load_ps(p + i + 16));
    a3 = _mm256_add_ps(a3, _mm256_load_ps(p + i + 24));
  }
  alignas(32) float out[8];
  _mm256_store_ps(out, _mm256_add_ps(_mm256_add_ps(a0, a1), _mm256_add_ps(a2, a3)));
  double s = 0;
  for (float v : out) s += v;
  return s;
}
#endif

bool has_avx512() {
#if BCNAV_BENCH_X86
  return __builtin_cpu_supports("avx512f");
#else
  return false;
#endif
}
bool has_vnni512() {
#if BCNAV_BENCH_X86
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vnni");
#else
  return false;
#endif
}
bool has_avx2() {
#if BCNAV_BENCH_X86
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
  return false;
#endif
}

double sum_floats(const float* p, std::size_t n) {
#if BCNAV_BENCH_X86
  if (has_avx2()) return sum_avx2(p, n);
#endif
  float a[8] = {};
  for (std::size_t i = 0; i + 8 <= n; i += 8)
    for (int k = 0; k < 8; ++k) a[k] += p[i + k];
  double s = 0;
  for (float v : a) s += v;
  return s;
}

// Read bandwidth in GB/s over `bytes` with `threads` threads (each reads its contiguous part):
// median and best of `passes` passes. The buffer is written once first so every page exists;
// the threads are started once and pass through a barrier around every pass.
void read_bandwidth(std::size_t bytes, int threads, int passes, double& median, double& best) {
  const std::size_t n = bytes / sizeof(float);
  std::unique_ptr<float, decltype(&std::free)> buf(
      static_cast<float*>(std::aligned_alloc(64, n * sizeof(float))), &std::free);
  for (std::size_t i = 0; i < n; ++i) buf.get()[i] = float(i & 1023) * 1e-3f;
  const std::size_t chunk = n / static_cast<std::size_t>(threads) / 32 * 32;
  std::vector<double> rates;
  Clock::time_point t0 = Clock::now();
  int pass = 0;
  // The completion step runs once per phase: even phases start a pass, odd ones end it.
  auto on_phase = [&]() noexcept {
    if (pass % 2 == 0) {
      t0 = Clock::now();
    } else if (pass > 1) {  // pass 0 warms up (TLB, clock)
      rates.push_back(double(chunk * sizeof(float)) * threads / seconds_since(t0) / 1e9);
    }
    ++pass;
  };
  std::barrier sync(threads, on_phase);
  std::vector<double> part(static_cast<std::size_t>(threads));
  auto reader = [&](int t) {
    for (int p = 0; p < passes + 1; ++p) {
      sync.arrive_and_wait();
      part[static_cast<std::size_t>(t)] +=
          sum_floats(buf.get() + chunk * static_cast<std::size_t>(t), chunk);
      sync.arrive_and_wait();
    }
  };
  std::vector<std::thread> others;
  for (int t = 1; t < threads; ++t) others.emplace_back(reader, t);
  reader(0);
  for (auto& t : others) t.join();
  double sink = 0;
  for (double v : part) sink += v;
  g_sink_f = float(sink);
  median = median_of(rates);
  best = *std::max_element(rates.begin(), rates.end());
}

}  // namespace

MachineInfo measure_machine(bool quick) {
  MachineInfo m;
  m.cpu = cpu_model();
  m.hardware_threads = static_cast<int>(std::thread::hardware_concurrency());
  m.l3_mb = last_level_cache_mb();
  // Other processes may share the cores: the clock and each peak are the best slice over a few
  // interleaved rounds, so a slice that ran undisturbed is found for each.
  const int rounds = quick ? 1 : 4;
  const double t = quick ? 0.04 : 0.08;
  double hz = 0;
  auto best_into = [&](Peak& p, double per_iter, double nominal, void (*body)(std::uint64_t)) {
    p.available = true;
    p.gflops = std::max(p.gflops, best_rate(t, per_iter, body) / 1e9);
    p.nominal_per_cycle = nominal;
  };
  for (int round = 0; round < rounds; ++round) {
    hz = std::max(hz, clock_hz(t));
#if BCNAV_BENCH_X86
    if (has_avx512()) best_into(m.avx512, 16.0 * 16 * 2, 64, fma512);
    if (has_avx2()) best_into(m.avx2, 12.0 * 8 * 2, 32, fma256);
    best_into(m.sse2, 8.0 * 4 * 2, 16, muladd128);
    if (has_vnni512()) best_into(m.vnni512, 16.0 * 64 * 2, 256, vnni512);
#endif
  }
  m.clock_ghz = hz / 1e9;
  for (Peak* p : {&m.avx512, &m.avx2, &m.sse2, &m.vnni512})
    p->per_cycle = p->available && m.clock_ghz > 0 ? p->gflops / m.clock_ghz : 0;
  const int passes = quick ? 3 : 15;
  const std::size_t bytes = std::size_t(m.buffer_mb) << 20;
  read_bandwidth(bytes, 1, passes, m.read_gbs_1t, m.read_gbs_1t_best);
  read_bandwidth(bytes, 2, passes, m.read_gbs_2t, m.read_gbs_2t_best);
  return m;
}

}  // namespace bcnav::tools::bench
