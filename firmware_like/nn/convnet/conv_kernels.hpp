// The ConvNet's convolution kernels as one table of functions per instruction set, like
// nn/kernels/float_kernels.hpp: `reference` (plain loops summing in double: the definition of
// correctness) and the fast ones, written once in conv_kernels_impl.inl and compiled for
// portable x86-64/any CPU and for AVX2+FMA. conv_kernels_for() picks by ISA.
//
// One sample at a time (the network loops over its batch), HWC tensors, conv weights
// [ky][kx][ci][co], 3x3, stride 2, zero padding 1: output pixel (oy, ox) reads input pixels
// (2 oy - 1 + ky, 2 ox - 1 + kx). No kernel allocates or keeps state.
#pragma once

#include "firmware_like/nn/cpu_features.hpp"

namespace bcnav::fw::nn {

struct ConvS2Geom {
  int in_h = 0, in_w = 0, in_c = 0, out_c = 0;
  constexpr int out_h() const { return (in_h + 1) / 2; }
  constexpr int out_w() const { return (in_w + 1) / 2; }
};

struct ConvKernels {
  const char* name;
  // out[oy][ox][co] = sum in[2oy-1+ky][2ox-1+kx][ci] * w[ky][kx][ci][co]
  void (*forward)(const ConvS2Geom& g, const float* in, const float* w, float* out);
  // d_in = the gradient of the input from d_out; w_t is the weights transposed to
  // [ky][kx][co][ci] (transpose_weights). d_in is overwritten.
  void (*backward_data)(const ConvS2Geom& g, const float* d_out, const float* w_t, float* d_in);
  // dw[ky][kx][ci][co] += sum over pixels of in * d_out (accumulates: the batch's sum).
  void (*backward_weights)(const ConvS2Geom& g, const float* in, const float* d_out, float* dw);
};

// [ky][kx][ci][co] -> [ky][kx][co][ci]
void transpose_weights(const ConvS2Geom& g, const float* w, float* w_t);

const ConvKernels& conv_kernels_reference();
const ConvKernels& conv_kernels_portable();
const ConvKernels& conv_kernels_avx2();  // x86-64 only; falls back to portable elsewhere
const ConvKernels& conv_kernels_for(Isa isa);

}  // namespace bcnav::fw::nn
