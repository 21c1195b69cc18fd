// The definition of Network<A>, for instantiating an Arch of one's own (tests do, with tiny
// shapes). network.cpp instantiates the configurations built into the library.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>

#include "firmware_like/nn/network.hpp"
#include "firmware_like/nn/rng.hpp"

namespace bcnav::fw::nn {

namespace network_detail {

// Conv weight gradients are reductions over output rows. They are summed in this many fixed
// chunks of rows, each into its own buffer, then added in chunk order: the result is the same
// bits whatever the thread count.
inline constexpr int kGradChunks = 8;
inline constexpr int kMaxThreads = 16;
inline constexpr int kMaxCalibration = 64;

// Column ranges of the dense update start on whole cache lines.
inline Range split_aligned(Range r, int part, int parts, int align) {
  const int blocks = (r.size() + align - 1) / align;
  const Range b = split(Range{0, blocks}, part, parts);
  return Range{std::min(r.end, r.begin + b.begin * align),
               std::min(r.end, r.begin + b.end * align)};
}

inline float sigmoid(float z) {
  return 1.0f / (1.0f + std::exp(-z));
}

}  // namespace network_detail

// The float buffers of a Network by name: pointers into its arena, where FloatLayout puts them.
struct FloatBuffers {
  float* params = nullptr;    // the master weights, ParamLayout order
  float* momentum = nullptr;  // the same layout
  float* x = nullptr;         // the image, in [0, 1]
  float* c1 = nullptr;        // conv1 + ReLU (kept for the backward pass) and its gradient
  float* d_c1 = nullptr;
  float* p1 = nullptr;  // pool1 and its gradient
  float* d_p1 = nullptr;
  float* c2 = nullptr;  // conv2 + ReLU and its gradient
  float* d_c2 = nullptr;
  float* p2 = nullptr;  // pool2 = dense1's input, and its gradient
  float* d_p2 = nullptr;
  float* h = nullptr;     // dense1 (+ ReLU)
  float* hd = nullptr;    // h after dropout
  float* mask = nullptr;  // dropout mask (0 or 1 / (1 - p))
  float* d_h = nullptr;
  float* d_hd = nullptr;
  float* logits = nullptr;
  float* out = nullptr;  // sigmoid(logits)
  float* d_logit = nullptr;
  float* conv1_partials = nullptr;  // conv weight gradients: kGradChunks partial sums ...
  float* conv2_partials = nullptr;
  float* conv1_grad = nullptr;  // ... and their sum (weights, then biases)
  float* conv2_grad = nullptr;
  float* absmax_partials = nullptr;  // dense1's per-row abs-max of the new weights, per task ...
  float* absmax = nullptr;           // ... and merged (read by the int8 refresh)
};

// The one list of a Network's float buffers: each FloatBuffers member with its size in floats,
// in arena order, each on a 64-byte boundary. arena_bytes() and the constructor both read it,
// so a new buffer is a FloatBuffers member and its line in of() (which fails to compile if a
// member is missing or listed twice).
struct FloatLayout {
  struct Buffer {
    float* FloatBuffers::*member = nullptr;
    std::size_t floats = 0;
    std::size_t offset = 0;  // bytes from the start of the block
  };
  static constexpr int kBuffers = sizeof(FloatBuffers) / sizeof(float*);

  Buffer buffers[kBuffers]{};
  std::size_t bytes = 0;  // the whole block

  static constexpr FloatLayout of(const Arch& a) {
    FloatLayout l{};
    int listed = 0;
    auto add = [&](float* FloatBuffers::*member, std::size_t floats) {
      for (int i = 0; i < listed; ++i) {
        if (l.buffers[i].member == member) throw std::logic_error("FloatLayout: listed twice");
      }
      if (listed == kBuffers) throw std::logic_error("FloatLayout: not a FloatBuffers member");
      l.buffers[listed++] = Buffer{member, floats, l.bytes};
      l.bytes += Arena::bytes_for<float>(floats);
    };
    const ParamLayout p = ParamLayout::of(a);
    const std::size_t dense = std::size_t(a.dense), out = std::size_t(a.out);
    const std::size_t conv1_grad = std::size_t(9) * a.in_c * a.conv1 + a.conv1;
    const std::size_t conv2_grad = std::size_t(9) * a.conv1 * a.conv2 + a.conv2;
    add(&FloatBuffers::params, p.total);
    add(&FloatBuffers::momentum, p.total);
    add(&FloatBuffers::x, a.input_size());
    add(&FloatBuffers::c1, a.c1_size());
    add(&FloatBuffers::d_c1, a.c1_size());
    add(&FloatBuffers::p1, a.p1_size());
    add(&FloatBuffers::d_p1, a.p1_size());
    add(&FloatBuffers::c2, a.c2_size());
    add(&FloatBuffers::d_c2, a.c2_size());
    add(&FloatBuffers::p2, a.flat());
    add(&FloatBuffers::d_p2, a.flat());
    add(&FloatBuffers::h, dense);
    add(&FloatBuffers::hd, dense);
    add(&FloatBuffers::mask, dense);
    add(&FloatBuffers::d_h, dense);
    add(&FloatBuffers::d_hd, dense);
    add(&FloatBuffers::logits, out);
    add(&FloatBuffers::out, out);
    add(&FloatBuffers::d_logit, out);
    add(&FloatBuffers::conv1_partials, network_detail::kGradChunks * conv1_grad);
    add(&FloatBuffers::conv2_partials, network_detail::kGradChunks * conv2_grad);
    add(&FloatBuffers::conv1_grad, conv1_grad);
    add(&FloatBuffers::conv2_grad, conv2_grad);
    add(&FloatBuffers::absmax_partials, std::size_t(network_detail::kMaxThreads) * dense);
    add(&FloatBuffers::absmax, dense);
    if (listed != kBuffers) throw std::logic_error("FloatLayout: a FloatBuffers member is missing");
    return l;
  }

  // The buffers' pointers into `block` (64-byte aligned, `bytes` long).
  FloatBuffers carve(std::span<std::byte> block) const {
    FloatBuffers b;
    for (const Buffer& buffer : buffers) {
      b.*buffer.member = reinterpret_cast<float*>(block.data() + buffer.offset);
    }
    return b;
  }
};

// The float buffers are the FloatBuffers base (carve_arena() points them into the arena).
template <Arch A>
struct Network<A>::Storage : FloatBuffers {
  // The fast kernels keep 16 output channels per vector (float_kernels.hpp, int8_kernels.hpp).
  static_assert(A.conv1 % 16 == 0 && A.conv2 % 16 == 0,
                "conv filter counts must be multiples of 16");
  static_assert(A.c2_h() >= 2 && A.c2_w() >= 2, "input too small for two conv+pool stages");
  static constexpr ParamLayout L = ParamLayout::of(A);
  static constexpr FloatLayout kFloats = FloatLayout::of(A);
  static constexpr ConvGeom g1{A.in_h, A.in_w, A.in_c, A.conv1};
  static constexpr ConvGeom g2{A.p1_h(), A.p1_w(), A.conv1, A.conv2};

  // The float buffers, then the int8 copy's block.
  static constexpr std::size_t arena_bytes() {
    return kFloats.bytes + Int8Network<A>::kArenaBytes + Arena::kAlign;
  }

  explicit Storage(const NetworkOptions& o)
      : options(o),
        pool(std::clamp(o.threads, 1, network_detail::kMaxThreads)),
        isa(supported_isa(o.isa)),
        kernels(float_kernels_for(isa)),
        arena(arena_bytes()),
        int8(carve_arena(), isa),
        rng(o.seed) {
    if (o.train.passes < 1) throw std::invalid_argument("nn::Network: train.passes must be >= 1");
    if (!(o.train.learning_rate > 0.0f) || !(o.train.momentum >= 0.0f && o.train.momentum < 1.0f)) {
      throw std::invalid_argument("nn::Network: learning rate must be > 0 and momentum in [0, 1)");
    }
    window = std::clamp(o.calibration_window, 1, network_detail::kMaxCalibration);
  }

  // The arena in its order: the float block (pointed into by the FloatBuffers base), then the
  // int8 copy's block, returned for int8's constructor. Called once, from the constructor.
  std::span<std::byte> carve_arena() {
    static_cast<FloatBuffers&>(*this) = kFloats.carve(arena.take_span(kFloats.bytes));
    return arena.take_span(Int8Network<A>::kArenaBytes);
  }

  int tasks() const { return pool.threads(); }

  // --- forward -------------------------------------------------------------------------------

  static void check_image_size(std::size_t bytes) {
    if (bytes != A.input_size()) {
      throw std::invalid_argument("nn::Network: image has " + std::to_string(bytes) +
                                  " bytes, the network takes " + std::to_string(A.input_size()) +
                                  " (" + std::to_string(A.in_w) + "x" + std::to_string(A.in_h) +
                                  " RGB8)");
    }
  }

  void load_input(std::span<const std::uint8_t> rgb) {
    check_image_size(rgb.size());
    for (std::size_t i = 0; i < rgb.size(); ++i) x[i] = static_cast<float>(rgb[i]) / 255.0f;
  }

  // training: keep the conv outputs for the backward pass and apply dropout.
  void forward(bool training) {
    const int n = tasks();
    const FloatKernels& k = kernels;
    float* const w = params;
    pool.run(n, [&](int t) {
      k.conv3x3_relu_pool(g1, x, w + L.conv1_w, w + L.conv1_b, training ? c1 : nullptr, p1,
                          split(Range{0, g1.pooled_h()}, t, n));
    });
    pool.run(n, [&](int t) {
      k.conv3x3_relu_pool(g2, p1, w + L.conv2_w, w + L.conv2_b, training ? c2 : nullptr, p2,
                          split(Range{0, g2.pooled_h()}, t, n));
    });
    pool.run(n, [&](int t) {
      k.dense(static_cast<int>(A.flat()), p2, w + L.dense1_w, w + L.dense1_b, h,
              split(Range{0, A.dense}, t, n));
    });
    if (A.dense_relu) {
      for (int i = 0; i < A.dense; ++i) h[i] = std::max(h[i], 0.0f);
    }
    if (training && A.dropout > 0.0f) {
      // Inverted dropout, as Keras does: kept units are scaled by 1 / (1 - p).
      const float keep_scale = 1.0f / (1.0f - A.dropout);
      for (int i = 0; i < A.dense; ++i) {
        mask[i] = rng.uniform01() < A.dropout ? 0.0f : keep_scale;
        hd[i] = h[i] * mask[i];
      }
    } else {
      std::memcpy(hd, h, sizeof(float) * A.dense);
    }
    k.dense(A.dense, hd, w + L.dense2_w, w + L.dense2_b, logits, Range{0, A.out});
    for (int i = 0; i < A.out; ++i) out[i] = network_detail::sigmoid(logits[i]);
  }

  void record_ranges() {
    const int slot = calibration_frames % window;
    p1_max[slot] = std::max(0.0f, kernels.max_value(p1, Range{0, static_cast<int>(A.p1_size())}));
    p2_max[slot] = std::max(0.0f, kernels.max_value(p2, Range{0, static_cast<int>(A.flat())}));
    h_min[slot] = *std::min_element(h, h + A.dense);
    h_max[slot] = *std::max_element(h, h + A.dense);
    ++calibration_frames;
    const int filled = std::min(calibration_frames, window);
    ActivationRanges r{};
    r.p1_max = *std::max_element(p1_max, p1_max + filled);
    r.p2_max = *std::max_element(p2_max, p2_max + filled);
    r.h_min = *std::min_element(h_min, h_min + filled);
    r.h_max = *std::max_element(h_max, h_max + filled);
    ranges = r;
  }

  // --- backward + update ---------------------------------------------------------------------

  float loss_and_output_gradient(std::span<const float> target) {
    float sum = 0.0f;
    for (int i = 0; i < A.out; ++i) {
      const float e = out[i] - target[i];
      sum += e * e;
      // d(MSE)/d(logit) = 2 e / d * network_detail::sigmoid'(logit)
      d_logit[i] = 2.0f * e / static_cast<float>(A.out) * out[i] * (1.0f - out[i]);
    }
    return sum / static_cast<float>(A.out);
  }

  // Backward through a conv layer's weights: fixed chunks, summed in order, then the SGD step.
  void conv_weight_step(const ConvGeom& g, const float* in, const float* d_out, float* partials,
                        float* grad, std::size_t w_at, std::size_t b_at) {
    const std::size_t nw = std::size_t(9) * g.in_c * g.out_c;
    const std::size_t nb = static_cast<std::size_t>(g.out_c);
    const std::size_t stride = nw + nb;
    const FloatKernels& k = kernels;
    pool.run(network_detail::kGradChunks, [&](int c) {
      float* part = partials + stride * static_cast<std::size_t>(c);
      k.conv3x3_backward_weights(g, in, d_out, part, part + nw,
                                 split(Range{0, g.out_h()}, c, network_detail::kGradChunks));
    });
    std::memcpy(grad, partials, sizeof(float) * stride);
    for (int c = 1; c < network_detail::kGradChunks; ++c) {
      const float* part = partials + stride * static_cast<std::size_t>(c);
      for (std::size_t i = 0; i < stride; ++i) grad[i] += part[i];
    }
    const float lr = options.train.learning_rate;
    const float mu = options.train.momentum;
    k.sgd_nesterov(grad, params + w_at, momentum + w_at, lr, mu, Range{0, static_cast<int>(nw)});
    k.sgd_nesterov(grad + nw, params + b_at, momentum + b_at, lr, mu,
                   Range{0, static_cast<int>(nb)});
  }

  void backward_and_update() {
    const FloatKernels& k = kernels;
    const float lr = options.train.learning_rate;
    const float mu = options.train.momentum;
    const int n = tasks();
    float* const w = params;
    float* const v = momentum;

    // dense2 (small): gradient into hd, then its weights and bias.
    k.dense_backward_sgd(A.dense, A.out, hd, d_logit, w + L.dense2_w, v + L.dense2_w, d_hd, lr, mu,
                         nullptr, Range{0, A.dense});
    k.sgd_nesterov(d_logit, w + L.dense2_b, v + L.dense2_b, lr, mu, Range{0, A.out});

    // Through dropout and ReLU.
    for (int i = 0; i < A.dense; ++i) {
      float gi = d_hd[i];
      if (A.dropout > 0.0f) gi *= mask[i];
      if (A.dense_relu && !(h[i] > 0.0f)) gi = 0.0f;
      d_h[i] = gi;
    }

    // dense1: one pass over its weights and momentum, split by input columns; each task keeps
    // its own per-row abs-max of the new weights, merged after (max is order-free).
    const int flat = static_cast<int>(A.flat());
    std::fill(absmax_partials, absmax_partials + std::size_t(n) * A.dense, 0.0f);
    pool.run(n, [&](int t) {
      k.dense_backward_sgd(flat, A.dense, p2, d_h, w + L.dense1_w, v + L.dense1_w, d_p2, lr, mu,
                           absmax_partials + std::size_t(t) * A.dense,
                           network_detail::split_aligned(Range{0, flat}, t, n, 64));
    });
    for (int o = 0; o < A.dense; ++o) {
      float m = 0.0f;
      for (int t = 0; t < n; ++t) m = std::max(m, absmax_partials[std::size_t(t) * A.dense + o]);
      absmax[o] = m;
    }
    absmax_valid = true;
    k.sgd_nesterov(d_h, w + L.dense1_b, v + L.dense1_b, lr, mu, Range{0, A.dense});

    // pool2 + ReLU, then conv2: input gradient (with the weights before the step), then step.
    pool.run(n, [&](int t) {
      k.maxpool2x2_relu_backward(g2.out_h(), g2.out_w(), g2.out_c, c2, d_p2, d_c2,
                                 split(Range{0, g2.pooled_h()}, t, n));
    });
    pool.run(n, [&](int t) {
      k.conv3x3_backward_data(g2, d_c2, w + L.conv2_w, d_p1, split(Range{0, g2.in_h}, t, n));
    });
    conv_weight_step(g2, p1, d_c2, conv2_partials, conv2_grad, L.conv2_w, L.conv2_b);

    // pool1 + ReLU, then conv1's weights (the image needs no gradient).
    pool.run(n, [&](int t) {
      k.maxpool2x2_relu_backward(g1.out_h(), g1.out_w(), g1.out_c, c1, d_p1, d_c1,
                                 split(Range{0, g1.pooled_h()}, t, n));
    });
    conv_weight_step(g1, x, d_c1, conv1_partials, conv1_grad, L.conv1_w, L.conv1_b);
  }

  // One SGD step on the image already in x.
  float train_step(std::span<const float> target, bool calibrate) {
    if (target.size() != static_cast<std::size_t>(A.out)) {
      throw std::invalid_argument("nn::Network: target has " + std::to_string(target.size()) +
                                  " values, the network has " + std::to_string(A.out) + " outputs");
    }
    for (const float t : target) {
      if (!std::isfinite(t)) throw std::invalid_argument("nn::Network: target is not finite");
    }
    forward(true);
    if (calibrate) record_ranges();
    const float loss = loss_and_output_gradient(target);
    backward_and_update();
    ++train_steps;
    return loss;
  }

  void initialize(std::uint64_t seed) {
    rng.reseed(seed);
    std::fill(params, params + L.total, 0.0f);
    std::fill(momentum, momentum + L.total, 0.0f);
    // Glorot (Xavier) uniform, Keras' default: limit sqrt(6 / (fan_in + fan_out)), where a
    // conv's fans are its receptive field times the channels in / out. Biases start at 0.
    auto glorot = [this](std::size_t at, std::size_t n, double fan_in, double fan_out) {
      const float limit = static_cast<float>(std::sqrt(6.0 / (fan_in + fan_out)));
      for (std::size_t i = 0; i < n; ++i) params[at + i] = rng.uniform(limit);
    };
    glorot(L.conv1_w, std::size_t(9) * A.in_c * A.conv1, 9.0 * A.in_c, 9.0 * A.conv1);
    glorot(L.conv2_w, std::size_t(9) * A.conv1 * A.conv2, 9.0 * A.conv1, 9.0 * A.conv2);
    glorot(L.dense1_w, A.flat() * A.dense, double(A.flat()), double(A.dense));
    glorot(L.dense2_w, std::size_t(A.dense) * A.out, double(A.dense), double(A.out));
    calibration_frames = 0;
    ranges = ActivationRanges{};
    absmax_valid = false;
    train_steps = 0;
  }

  NetworkOptions options;
  ThreadPool pool;
  Isa isa;
  const FloatKernels& kernels;
  Arena arena;
  bool absmax_valid = false;
  Int8Network<A> int8;
  bool int8_ready = false;
  Rng rng;
  std::uint64_t train_steps = 0;

  int window = 16;
  int calibration_frames = 0;
  float p1_max[network_detail::kMaxCalibration]{};
  float p2_max[network_detail::kMaxCalibration]{};
  float h_min[network_detail::kMaxCalibration]{};
  float h_max[network_detail::kMaxCalibration]{};
  ActivationRanges ranges{};
};

template <Arch A>
Network<A>::Network(const NetworkOptions& options) : s_(std::make_unique<Storage>(options)) {
  s_->initialize(options.seed);
}

template <Arch A>
Network<A>::~Network() = default;

template <Arch A>
void Network<A>::forward(std::span<const std::uint8_t> rgb, std::span<float> out) {
  if (out.size() < static_cast<std::size_t>(A.out)) {
    throw std::invalid_argument("nn::Network::forward: output span too small");
  }
  s_->load_input(rgb);
  s_->forward(false);
  s_->record_ranges();
  std::memcpy(out.data(), s_->out, sizeof(float) * A.out);
}

template <Arch A>
void Network<A>::forward_int8(std::span<const std::uint8_t> rgb, std::span<float> out) {
  if (!s_->int8_ready) {
    throw std::logic_error("nn::Network::forward_int8: refresh_int8() has not been called");
  }
  Storage::check_image_size(rgb.size());
  if (out.size() < static_cast<std::size_t>(A.out)) {
    throw std::invalid_argument("nn::Network::forward_int8: output span too small");
  }
  s_->int8.forward(rgb, out, s_->pool);
}

template <Arch A>
float Network<A>::train(std::span<const std::uint8_t> rgb, std::span<const float> target) {
  s_->load_input(rgb);
  const float first = s_->train_step(target, true);
  for (int pass = 1; pass < s_->options.train.passes; ++pass) s_->train_step(target, false);
  return first;
}

template <Arch A>
float Network<A>::train_step(std::span<const std::uint8_t> rgb, std::span<const float> target) {
  s_->load_input(rgb);
  return s_->train_step(target, true);
}

template <Arch A>
void Network<A>::refresh_int8() {
  if (s_->calibration_frames == 0) {
    throw std::logic_error(
        "nn::Network::refresh_int8: no activation ranges yet (run forward or train first)");
  }
  // (Not params(): the writable accessor would mark the abs-max stale.)
  s_->int8.refresh({s_->params, kLayout.total}, s_->ranges, s_->absmax_valid ? s_->absmax : nullptr,
                   s_->pool);
  s_->int8_ready = true;
}

template <Arch A>
std::span<float> Network<A>::params() {
  s_->absmax_valid = false;  // the caller may write them
  return {s_->params, kLayout.total};
}

template <Arch A>
std::span<const float> Network<A>::params() const {
  return {s_->params, kLayout.total};
}

template <Arch A>
std::span<float> Network<A>::momentum() {
  return {s_->momentum, kLayout.total};
}

template <Arch A>
void Network<A>::copy_weights_from(const Network& other) {
  if (&other == this) return;
  std::memcpy(s_->params, other.s_->params, sizeof(float) * kLayout.total);
  std::memcpy(s_->absmax, other.s_->absmax, sizeof(float) * A.dense);
  s_->absmax_valid = other.s_->absmax_valid;
  s_->ranges = other.s_->ranges;
  // The receiver calibrates from the sender's ranges until it sees frames of its own.
  s_->calibration_frames = std::max(s_->calibration_frames, other.s_->calibration_frames);
  const int filled = std::min(s_->calibration_frames, s_->window);
  for (int i = 0; i < filled; ++i) {
    s_->p1_max[i] = other.s_->ranges.p1_max;
    s_->p2_max[i] = other.s_->ranges.p2_max;
    s_->h_min[i] = other.s_->ranges.h_min;
    s_->h_max[i] = other.s_->ranges.h_max;
  }
}

template <Arch A>
std::optional<WeightsError> Network<A>::save(const std::string& path) const {
  return save_weights(path, A, params());
}

template <Arch A>
std::optional<WeightsError> Network<A>::load(const std::string& path) {
  if (auto e = load_weights(path, A, {s_->params, kLayout.total})) return e;
  std::fill(s_->momentum, s_->momentum + kLayout.total, 0.0f);
  s_->absmax_valid = false;
  s_->int8_ready = false;
  return std::nullopt;
}

template <Arch A>
void Network<A>::initialize(std::uint64_t seed) {
  s_->initialize(seed);
}

template <Arch A>
const Int8Network<A>& Network<A>::int8() const {
  return s_->int8;
}

template <Arch A>
const ActivationRanges& Network<A>::activation_ranges() const {
  return s_->ranges;
}

template <Arch A>
int Network<A>::threads() const {
  return s_->pool.threads();
}

template <Arch A>
Isa Network<A>::isa() const {
  return s_->isa;
}

template <Arch A>
std::uint64_t Network<A>::train_steps() const {
  return s_->train_steps;
}

}  // namespace bcnav::fw::nn
