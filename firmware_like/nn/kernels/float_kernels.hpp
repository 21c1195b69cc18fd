// The float kernels of the CNN as one table of functions, one table per instruction set.
//
// `reference` is plain loops written to be obviously right; the others (`portable`, blocked C++
// the compiler may vectorise; `avx2`; `avx512`) must agree with it within float rounding.
// `float_kernels_best()` picks the fastest the CPU supports, once, at run time.
//
// Rules every implementation follows:
//  - Shapes are given at run time; the network passes its compile-time shapes.
//  - Tensors are HWC; conv weights [ky][kx][ci][co]; dense weights [out][in].
//  - Work is split by a half-open range (rows, output units or input columns) so a thread pool
//    can share it. The value of every output element is the same however a caller splits the
//    range, so results never depend on the thread count. A kernel writes only the outputs of
//    its range (reductions across ranges - conv weight gradients - go to a per-range buffer the
//    caller sums in a fixed order).
//  - No kernel allocates memory or keeps state.
//
// Shape constraints (the reference accepts any shape; portable, avx2 and avx512 assert these in
// debug builds):
//  - conv3x3_relu, conv3x3_relu_pool, conv3x3_backward_weights: out_c a multiple of 16, any
//    in_c >= 1, in_h, in_w >= 3.
//  - conv3x3_backward_data: in_c and out_c multiples of 16 (it is only needed for conv2, whose
//    input channels are conv1's filters).
//  - maxpool2x2, maxpool2x2_relu_backward, dense, dense_backward_sgd, sgd_nesterov, max_value,
//    max_abs: any sizes.
//  - Pointers need no particular alignment (unaligned vector loads are used).
//  - dense_backward_sgd updates absmax[o] for EVERY row o, whatever its column range: calls that
//    run concurrently need separate absmax buffers (merged by max afterwards) or null.
//  - conv3x3_backward_data uses a 36 KB stack buffer (the transposed weights of one block).
#pragma once

#include <cstddef>

#include "firmware_like/nn/cpu_features.hpp"

namespace bcnav::fw::nn {

struct Range {
  int begin = 0;
  int end = 0;
  constexpr int size() const { return end - begin; }
};

// A 3x3 "valid" convolution, stride 1: out is (in_h-2) x (in_w-2) x out_c.
struct ConvGeom {
  int in_h = 0, in_w = 0, in_c = 0, out_c = 0;
  constexpr int out_h() const { return in_h - 2; }
  constexpr int out_w() const { return in_w - 2; }
  constexpr int pooled_h() const { return out_h() / 2; }
  constexpr int pooled_w() const { return out_w() / 2; }
};

struct FloatKernels {
  const char* name;

  // out[y][x][co] = max(0, b[co] + sum_{ky,kx,ci} in[y+ky][x+kx][ci] * w[ky][kx][ci][co])
  // for output rows y in `rows`.
  void (*conv3x3_relu)(const ConvGeom& g, const float* in, const float* w, const float* b,
                       float* out, Range rows);

  // conv3x3_relu followed by 2x2 max pooling, for pooled rows py in `pooled_rows` (conv rows
  // 2py and 2py+1). Writes `pooled` ([pooled_h][pooled_w][out_c]) and, when `conv_out` is not
  // null, the conv output rows it used (kept for the backward pass). An odd last conv row or
  // column is dropped by the pooling (floor) and, if conv_out is given, still written by the
  // call whose range ends at pooled_h.
  void (*conv3x3_relu_pool)(const ConvGeom& g, const float* in, const float* w, const float* b,
                            float* conv_out, float* pooled, Range pooled_rows);

  // 2x2 max pooling (floor) of an h x w x c tensor, for pooled rows in `pooled_rows`.
  void (*maxpool2x2)(int h, int w, int c, const float* in, float* out, Range pooled_rows);

  // y[o] = b[o] + sum_i w[o][i] * x[i], for o in `outs`.
  void (*dense)(int in, const float* x, const float* w, const float* b, float* y, Range outs);

  // Backward through ReLU and 2x2 max pooling. For pooled rows in `pooled_rows`, writes the
  // conv rows 2py, 2py+1 of d_conv: the pooled gradient goes to the first maximum of each 2x2
  // window in row-major order, if that maximum is > 0 (ReLU passes it); every other element
  // gets 0. The call whose range ends at pooled_h also zeroes an odd last conv row; an odd last
  // column is zeroed by every call.
  void (*maxpool2x2_relu_backward)(int h, int w, int c, const float* conv_out,
                                   const float* d_pooled, float* d_conv, Range pooled_rows);

  // Weight and bias gradients of a 3x3 conv over the output rows `out_rows`:
  //   dw[ky][kx][ci][co] = sum_{y in rows, x} in[y+ky][x+kx][ci] * d_out[y][x][co]
  //   db[co]             = sum_{y in rows, x} d_out[y][x][co]
  // Overwrites dw (9*in_c*out_c) and db (out_c).
  void (*conv3x3_backward_weights)(const ConvGeom& g, const float* in, const float* d_out,
                                   float* dw, float* db, Range out_rows);

  // Input gradient of a 3x3 conv for input rows in `in_rows`:
  //   d_in[y][x][ci] = sum_{ky,kx,co} d_out[y-ky][x-kx][co] * w[ky][kx][ci][co]
  // over the (y-ky, x-kx) that are inside the output.
  void (*conv3x3_backward_data)(const ConvGeom& g, const float* d_out, const float* w, float* d_in,
                                Range in_rows);

  // Backward of a dense layer fused with its Nesterov SGD step, for input columns in `cols`
  // (every output row o is visited for each column i, so dx needs no cross-range reduction):
  //   dx[i]   = sum_o w[o][i] * dy[o]            (the weights before the step; skipped if
  //                                                dx is null)
  //   g       = dy[o] * x[i]
  //   v[o][i] = mu * v[o][i] - lr * g
  //   w[o][i] = w[o][i] + mu * v[o][i] - lr * g
  //   absmax[o] = max(absmax[o], |new w[o][i]|)   (skipped if absmax is null; the caller
  //                                                zeroes it, the int8 refresh reads it)
  // The bias of the layer is stepped by sgd_nesterov with g = dy.
  void (*dense_backward_sgd)(int in, int out, const float* x, const float* dy, float* w, float* v,
                             float* dx, float lr, float mu, float* absmax, Range cols);

  // Nesterov SGD on a flat tensor, for elements in [range.begin, range.end):
  //   v = mu * v - lr * g;  w = w + mu * v - lr * g
  void (*sgd_nesterov)(const float* g, float* w, float* v, float lr, float mu, Range range);

  // The largest of v[range.begin .. range.end) (-infinity for an empty range), for the int8
  // calibration of activation ranges. Inputs are finite; max is exact, so the result is the
  // same whatever the order or split.
  float (*max_value)(const float* v, Range range);

  // The largest |v[i]| over the range (0 for an empty range): the per-row scale of the int8
  // weight quantization. Exact, like max_value.
  float (*max_abs)(const float* v, Range range);
};

const FloatKernels& float_kernels_reference();
const FloatKernels& float_kernels_portable();
const FloatKernels& float_kernels_avx2();    // requires avx2_supported()
const FloatKernels& float_kernels_avx512();  // requires avx512_supported()
const FloatKernels& float_kernels_best();
// The table of `isa`, or of the best ISA below it that this CPU runs.
const FloatKernels& float_kernels_for(Isa isa);

}  // namespace bcnav::fw::nn
