// Shared helpers of the float kernel tests.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "firmware_like/nn/cpu_features.hpp"
#include "firmware_like/nn/kernels/float_kernels.hpp"

namespace bcnav::fw::nn::test {

// The fast tables this machine can run (portable always).
inline std::vector<const FloatKernels*> fast_kernels() {
  std::vector<const FloatKernels*> ks{&float_kernels_portable()};
  if (avx2_supported()) ks.push_back(&float_kernels_avx2());
  if (avx512_supported()) ks.push_back(&float_kernels_avx512());
  return ks;
}
// The same plus the reference.
inline std::vector<const FloatKernels*> all_kernels() {
  auto ks = fast_kernels();
  ks.insert(ks.begin(), &float_kernels_reference());
  return ks;
}

inline std::string kernel_name(const ::testing::TestParamInfo<const FloatKernels*>& info) {
  return info.param->name;
}

inline std::vector<float> random_vec(std::size_t n, float lo, float hi, std::uint32_t seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<float> d(lo, hi);
  std::vector<float> v(n);
  for (auto& x : v) x = d(gen);
  return v;
}

inline std::vector<float> abs_vec(const std::vector<float>& v) {
  std::vector<float> a(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) a[i] = std::fabs(v[i]);
  return a;
}

// |got - want| <= rel * scale[i] (+ a tiny absolute floor), scale = the sum of |terms|.
inline ::testing::AssertionResult near_scaled(const std::vector<float>& got,
                                              const std::vector<float>& want,
                                              const std::vector<float>& scale, double rel = 1e-5) {
  if (got.size() != want.size() || got.size() != scale.size())
    return ::testing::AssertionFailure() << "size mismatch";
  std::size_t bad = 0, first = 0;
  for (std::size_t i = 0; i < got.size(); ++i) {
    const double tol = rel * double(scale[i]) + 1e-30;
    if (!(std::fabs(double(got[i]) - double(want[i])) <= tol)) {
      if (bad == 0) first = i;
      ++bad;
    }
  }
  if (bad == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << bad << " of " << got.size() << " elements differ; first [" << first << "] got "
         << got[first] << " want " << want[first] << " scale " << scale[first];
}

inline ::testing::AssertionResult bit_equal(const std::vector<float>& a,
                                            const std::vector<float>& b) {
  if (a.size() != b.size()) return ::testing::AssertionFailure() << "size mismatch";
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::memcmp(&a[i], &b[i], sizeof(float)) != 0)
      return ::testing::AssertionFailure()
             << "element " << i << " differs: " << a[i] << " vs " << b[i];
  return ::testing::AssertionSuccess();
}

// Every element outside [begin, end) still equals `sentinel`.
inline ::testing::AssertionResult untouched_outside(const std::vector<float>& v, std::size_t begin,
                                                    std::size_t end, float sentinel) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if ((i < begin || i >= end) && !(v[i] == sentinel))
      return ::testing::AssertionFailure() << "element " << i << " outside [" << begin << ", "
                                           << end << ") was written: " << v[i];
  return ::testing::AssertionSuccess();
}

constexpr float kSentinel = -777.25f;

}  // namespace bcnav::fw::nn::test
