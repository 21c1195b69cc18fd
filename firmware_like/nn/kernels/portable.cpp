// The portable float kernels: the same blocked loops as the AVX2 / AVX-512 kernels over a
// plain-C++ "vector" of 4 floats the compiler maps to whatever SIMD the target has (SSE2,
// NEON, ...). The fallback for processors without the x86 kernels. Compiled with
// -ffp-contract=off so a*b+c is rounded the same way in every lane and tail.
#include <algorithm>
#include <cassert>
#include <cstddef>
#include <type_traits>

#include "firmware_like/nn/kernels/float_kernels.hpp"

namespace bcnav::fw::nn {
namespace {

struct V {
  static constexpr int W = 4;
  struct T {
    float v[W];
  };
  static T zero() { return T{{0.0f, 0.0f, 0.0f, 0.0f}}; }
  static T set1(float f) { return T{{f, f, f, f}}; }
  static T load(const float* p) { return T{{p[0], p[1], p[2], p[3]}}; }
  static void store(float* p, T t) {
    for (int i = 0; i < W; ++i) p[i] = t.v[i];
  }
  static T load_n(const float* p, int n) {
    T t = zero();
    for (int i = 0; i < n; ++i) t.v[i] = p[i];
    return t;
  }
  static void store_n(float* p, T t, int n) {
    for (int i = 0; i < n; ++i) p[i] = t.v[i];
  }
  template <class F>
  static T map2(T a, T b, F f) {
    T r;
    for (int i = 0; i < W; ++i) r.v[i] = f(a.v[i], b.v[i]);
    return r;
  }
  static T fma(T a, T b, T c) {
    T r;
    for (int i = 0; i < W; ++i) r.v[i] = a.v[i] * b.v[i] + c.v[i];
    return r;
  }
  static T mul(T a, T b) {
    return map2(a, b, [](float x, float y) { return x * y; });
  }
  static T add(T a, T b) {
    return map2(a, b, [](float x, float y) { return x + y; });
  }
  static T sub(T a, T b) {
    return map2(a, b, [](float x, float y) { return x - y; });
  }
  static T max(T a, T b) {
    return map2(a, b, [](float x, float y) { return x > y ? x : y; });
  }
  static T abs(T a) {
    return map2(a, a, [](float x, float) { return x < 0.0f ? -x : x; });
  }
  static float hsum(T a) { return (a.v[0] + a.v[1]) + (a.v[2] + a.v[3]); }
  static float hmax(T a) { return std::max(std::max(a.v[0], a.v[1]), std::max(a.v[2], a.v[3])); }
  static void prefetch(const float* p) {
#if defined(__GNUC__)
    __builtin_prefetch(p);
#else
    (void)p;
#endif
  }
  // The gradient g of a 2x2 window goes to its first maximum if that is > 0; 0 elsewhere.
  static void pool_backward(T a, T b, T c, T d, T g, T& da, T& db, T& dc, T& dd) {
    for (int i = 0; i < W; ++i) {
      const float m = std::max(std::max(a.v[i], b.v[i]), std::max(c.v[i], d.v[i]));
      const bool pos = m > 0.0f;
      const bool sa = pos && a.v[i] == m;
      const bool sb = pos && !sa && b.v[i] == m;
      const bool sc = pos && !sa && !sb && c.v[i] == m;
      const bool sd = pos && !sa && !sb && !sc;
      da.v[i] = sa ? g.v[i] : 0.0f;
      db.v[i] = sb ? g.v[i] : 0.0f;
      dc.v[i] = sc ? g.v[i] : 0.0f;
      dd.v[i] = sd ? g.v[i] : 0.0f;
    }
  }
};

constexpr int kConvNV = 2;
constexpr int kConvAcc = 8;
constexpr int kDenseRows = 4;
constexpr int kBwNV = 2;
constexpr int kBwK = 2;
constexpr int kBdNV = 2;
constexpr int kBdPC = 4;

#include "firmware_like/nn/kernels/simd_impl.inl"

constexpr FloatKernels kPortable = make_kernels("portable");

}  // namespace

const FloatKernels& float_kernels_portable() {
  return kPortable;
}

}  // namespace bcnav::fw::nn
