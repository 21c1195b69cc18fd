#include "firmware_like/nn/convnet/convnet.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "firmware_like/nn/arena.hpp"
#include "firmware_like/nn/convnet/conv_kernels.hpp"
#include "firmware_like/nn/convnet/convnet_int8.hpp"
#include "firmware_like/nn/convnet/convnet_weights.hpp"
#include "firmware_like/nn/rng.hpp"

namespace bcnav::fw::nn {

namespace {

constexpr float kBnEpsilon = 1e-5f;
constexpr int kMaxBatch = 256;
constexpr int kMaxCalibration = 64;

float sigmoid(float z) {
  return 1.0f / (1.0f + std::exp(-z));
}

// out[b][o] = bias[o] + sum_i in[b][i] w[i][o]  (w is [in][out]: rows of outputs streamed)
void dense_forward(int n, int in_n, int out_n, const float* in, const float* w, const float* bias,
                   float* out) {
  for (int b = 0; b < n; ++b) {
    float* o = out + std::size_t(b) * out_n;
    std::copy(bias, bias + out_n, o);
    const float* x = in + std::size_t(b) * in_n;
    for (int i = 0; i < in_n; ++i) {
      const float v = x[i];
      if (v == 0.0f) continue;  // after ReLU most inputs are 0
      const float* row = w + std::size_t(i) * out_n;
      for (int j = 0; j < out_n; ++j) o[j] += v * row[j];
    }
  }
}

// The weight and bias gradients (accumulated over the batch) and the input gradient. Row by
// row of w, so each row of w and of d_w is read once for the whole batch; each dot product in
// kLanes lane-wise partial sums (which the compiler vectorizes) added up in a fixed order.
void dense_backward(int n, int in_n, int out_n, const float* in, const float* w, const float* d_out,
                    float* d_w, float* d_b, float* d_in) {
  constexpr int kLanes = 8;
  for (int b = 0; b < n; ++b) {
    const float* g = d_out + std::size_t(b) * out_n;
    for (int j = 0; j < out_n; ++j) d_b[j] += g[j];
  }
  const int full = out_n / kLanes * kLanes;
  for (int i = 0; i < in_n; ++i) {
    const float* row = w + std::size_t(i) * out_n;
    float* d_row = d_w + std::size_t(i) * out_n;
    for (int b = 0; b < n; ++b) {
      const float* g = d_out + std::size_t(b) * out_n;
      const float v = in[std::size_t(b) * in_n + i];
      if (v != 0.0f) {  // after ReLU most inputs are 0
        for (int j = 0; j < out_n; ++j) d_row[j] += v * g[j];
      }
      if (d_in == nullptr) continue;
      float part[kLanes] = {};
      for (int j0 = 0; j0 < full; j0 += kLanes) {
        for (int l = 0; l < kLanes; ++l) part[l] += row[j0 + l] * g[j0 + l];
      }
      static_assert(kLanes == 8);
      float s =
          ((part[0] + part[1]) + (part[2] + part[3])) + ((part[4] + part[5]) + (part[6] + part[7]));
      for (int j = full; j < out_n; ++j) s += row[j] * g[j];
      d_in[std::size_t(b) * in_n + i] = s;
    }
  }
}

// Batch normalization's per-channel sums over `pixels` rows of C channels, shifted by k (a value
// near the channel's mean, so the variance from them does not cancel): s1 += sum (z - k),
// s2 += sum (z - k)^2. Float partial sums over runs of kRun pixels (vectorized over the
// channels), each run added to the double totals.
constexpr std::size_t kRun = 256;

void shifted_sums(const float* z, std::size_t pixels, int C, const float* k, double* s1,
                  double* s2) {
  float p1[512], p2[512];
  for (std::size_t p0 = 0; p0 < pixels; p0 += kRun) {
    const std::size_t p_end = std::min(pixels, p0 + kRun);
    std::fill_n(p1, C, 0.0f);
    std::fill_n(p2, C, 0.0f);
    for (std::size_t p = p0; p < p_end; ++p) {
      const float* zp = z + p * C;
      for (int c = 0; c < C; ++c) {
        const float d = zp[c] - k[c];
        p1[c] += d;
        p2[c] += d * d;
      }
    }
    for (int c = 0; c < C; ++c) {
      s1[c] += p1[c];
      s2[c] += p2[c];
    }
  }
}

// Through ReLU (d_act zeroed in place where act is not > 0), then the sums batch norm's
// backward needs: dg = sum d_act * xhat, db = sum d_act, xhat = (z - mean) invstd.
void relu_and_norm_sums(float* d_act, const float* act, const float* z, std::size_t pixels, int C,
                        const float* mean, const float* invstd, double* dg, double* db) {
  float part_g[512], part_b[512];
  for (std::size_t p0 = 0; p0 < pixels; p0 += kRun) {
    const std::size_t p1 = std::min(pixels, p0 + kRun);
    std::fill_n(part_g, C, 0.0f);
    std::fill_n(part_b, C, 0.0f);
    for (std::size_t p = p0; p < p1; ++p) {
      float* dp = d_act + p * C;
      const float* ap = act + p * C;
      const float* zp = z + p * C;
      for (int c = 0; c < C; ++c) {
        const float d = ap[c] > 0.0f ? dp[c] : 0.0f;
        dp[c] = d;
        part_g[c] += d * ((zp[c] - mean[c]) * invstd[c]);
        part_b[c] += d;
      }
    }
    for (int c = 0; c < C; ++c) {
      dg[c] += part_g[c];
      db[c] += part_b[c];
    }
  }
}

}  // namespace

const char* to_string(Loss loss) {
  return loss == Loss::kMse ? "mse" : "bce";
}

std::optional<Loss> parse_loss(std::string_view text) {
  if (text == "mse") return Loss::kMse;
  if (text == "bce") return Loss::kBce;
  return std::nullopt;
}

struct ConvNet::Storage {
  ConvNetArch a;
  ConvNetOptions o;
  ConvNetLayout L;
  Isa isa;
  const ConvKernels& k;
  std::array<ConvS2Geom, kMaxConvLayers> geom{};
  std::size_t max_act = 0;   // floats of the largest layer output, one sample
  std::size_t bn_total = 0;  // channels over all layers
  std::array<std::size_t, kMaxConvLayers> bn_at{};
  Arena arena;

  float* params;  // trained weights
  float* grad;
  float* m;
  float* v;
  float* avg;       // averaged weights (== params while averaging is off)
  float* run_mean;  // running normalization statistics of the trained weights, bn_total each
  float* run_var;
  float* avg_mean;  // and of the averaged weights (measured on the same batches)
  float* avg_var;
  float* x;                                       // batch x input (normalized)
  std::array<float*, kMaxConvLayers> z{}, act{};  // batch x layer output: conv, after BN+ReLU
  float* batch_mean;                              // bn_total: this batch's statistics
  float* batch_invstd;
  float* head_pre;  // batch x head
  float* head_act;
  float* out;  // batch x out (sigmoid)
  float* d_logit;
  float* d_head;
  float* d_act;  // batch x max_act
  float* d_z;
  float* w_t;       // the largest conv's transposed weights
  float* bn_scale;  // inference: per channel gamma / sqrt(var + eps), and shift
  float* bn_shift;
  ConvNetInt8 int8;
  bool int8_ready = false;
  float norm_lut[256];
  float output_weight[kMaxOutputs];
  std::uint64_t steps = 0;
  Rng rng;
  int window = 16;
  int calibration_frames = 0;
  float act_max[kMaxCalibration][kMaxConvLayers + 1]{};  // + the head

  static std::size_t arena_size(const ConvNetArch& a, int batch, const ConvNetLayout& L,
                                std::size_t max_act, std::size_t bn_total) {
    const auto B = static_cast<std::size_t>(batch);
    std::size_t bytes = 5 * Arena::bytes_for<float>(L.total);
    bytes += 6 * Arena::bytes_for<float>(bn_total);
    bytes += Arena::bytes_for<float>(B * a.input_size());
    for (int l = 0; l < a.layers; ++l) {
      const std::size_t n = B * std::size_t(a.map(l)) * a.map(l) * a.channels[l];
      bytes += 2 * Arena::bytes_for<float>(n);
    }
    bytes += 3 * Arena::bytes_for<float>(B * std::size_t(a.head_out()));
    bytes += 2 * Arena::bytes_for<float>(B * std::size_t(a.out));
    bytes += 2 * Arena::bytes_for<float>(B * max_act);
    std::size_t widest = 0;
    for (int l = 0; l < a.layers; ++l) widest = std::max(widest, L.conv_w[l].n);
    bytes += Arena::bytes_for<float>(widest);
    bytes += 2 * Arena::bytes_for<float>(bn_total);
    bytes += ConvNetInt8::arena_bytes(a) + Arena::kAlign;
    return bytes;
  }

  static std::size_t largest_act(const ConvNetArch& a) {
    std::size_t m = a.input_size();
    for (int l = 0; l < a.layers; ++l)
      m = std::max(m, std::size_t(a.map(l)) * a.map(l) * a.channels[l]);
    return m;
  }
  static std::size_t channels_total(const ConvNetArch& a) {
    std::size_t n = 0;
    for (int l = 0; l < a.layers; ++l) n += static_cast<std::size_t>(a.channels[l]);
    return n;
  }
  static const ConvNetArch& checked(const ConvNetArch& a, const ConvNetOptions& o) {
    if (const std::string e = check(a); !e.empty())
      throw std::invalid_argument("nn::ConvNet: " + e);
    if (const std::string e = check(o.optimizer); !e.empty()) {
      throw std::invalid_argument("nn::ConvNet: " + e);
    }
    if (o.batch < 1 || o.batch > kMaxBatch) {
      throw std::invalid_argument("nn::ConvNet: batch must be 1 to " + std::to_string(kMaxBatch));
    }
    if (!o.output_weights.empty()) {
      if (static_cast<int>(o.output_weights.size()) != a.out) {
        throw std::invalid_argument("nn::ConvNet: " + std::to_string(o.output_weights.size()) +
                                    " output weights for " + std::to_string(a.out) + " outputs");
      }
      for (const float w : o.output_weights) {
        if (!(w >= 0.0f && std::isfinite(w))) {
          throw std::invalid_argument("nn::ConvNet: an output weight must be finite and >= 0");
        }
      }
    }
    if (!(o.bn_momentum > 0.0f && o.bn_momentum <= 1.0f)) {
      throw std::invalid_argument("nn::ConvNet: normalization momentum must be in (0, 1]");
    }
    return a;
  }

  Storage(const ConvNetArch& arch, const ConvNetOptions& options)
      : a(checked(arch, options)),
        o(options),
        L(ConvNetLayout::of(arch)),
        isa(supported_isa(options.isa)),
        k(conv_kernels_for(isa)),
        max_act(largest_act(arch)),
        bn_total(channels_total(arch)),
        arena(arena_size(arch, options.batch, L, max_act, bn_total)),
        int8(arch),
        rng(options.seed) {
    const auto B = static_cast<std::size_t>(o.batch);
    params = arena.take<float>(L.total);
    grad = arena.take<float>(L.total);
    m = arena.take<float>(L.total);
    v = arena.take<float>(L.total);
    avg = arena.take<float>(L.total);
    run_mean = arena.take<float>(bn_total);
    run_var = arena.take<float>(bn_total);
    avg_mean = arena.take<float>(bn_total);
    avg_var = arena.take<float>(bn_total);
    batch_mean = arena.take<float>(bn_total);
    batch_invstd = arena.take<float>(bn_total);
    x = arena.take<float>(B * a.input_size());
    std::size_t bn = 0;
    for (int l = 0; l < a.layers; ++l) {
      geom[l] = ConvS2Geom{l == 0 ? a.in : a.map(l - 1), l == 0 ? a.in : a.map(l - 1), a.in_c(l),
                           a.channels[l]};
      const std::size_t n = B * std::size_t(a.map(l)) * a.map(l) * a.channels[l];
      z[l] = arena.take<float>(n);
      act[l] = arena.take<float>(n);
      bn_at[l] = bn;
      bn += static_cast<std::size_t>(a.channels[l]);
    }
    head_pre = arena.take<float>(B * a.head_out());
    head_act = arena.take<float>(B * a.head_out());
    d_head = arena.take<float>(B * a.head_out());
    out = arena.take<float>(B * a.out);
    d_logit = arena.take<float>(B * a.out);
    d_act = arena.take<float>(B * max_act);
    d_z = arena.take<float>(B * max_act);
    std::size_t widest = 0;
    for (int l = 0; l < a.layers; ++l) widest = std::max(widest, L.conv_w[l].n);
    w_t = arena.take<float>(widest);
    bn_scale = arena.take<float>(bn_total);
    bn_shift = arena.take<float>(bn_total);
    int8.attach(arena.take_span(ConvNetInt8::arena_bytes(a)));
    for (int j = 0; j < a.out; ++j)
      output_weight[j] = o.output_weights.empty() ? 1.0f : o.output_weights[std::size_t(j)];
    for (int i = 0; i < 256; ++i) norm_lut[i] = (static_cast<float>(i) / 255.0f - 0.5f) / 0.25f;
    window = std::clamp(o.calibration_window, 1, kMaxCalibration);
    initialize(o.seed);
  }

  void initialize(std::uint64_t seed) {
    rng.reseed(seed);
    std::fill(params, params + L.total, 0.0f);
    auto uniform = [&](const ConvNetLayout::Tensor& t, double fan_in, double fan_out, bool he) {
      const double limit = he ? std::sqrt(6.0 / fan_in) : std::sqrt(6.0 / (fan_in + fan_out));
      for (std::size_t i = 0; i < t.n; ++i)
        params[t.at + i] = rng.uniform(static_cast<float>(limit));
    };
    for (int l = 0; l < a.layers; ++l) {
      uniform(L.conv_w[l], 9.0 * a.in_c(l), 9.0 * a.channels[l], true);
      std::fill_n(params + L.bn_gamma[l].at, L.bn_gamma[l].n, 1.0f);
    }
    if (a.head > 0) uniform(L.head_w, double(a.flat()), double(a.head), true);
    uniform(L.out_w, double(a.head > 0 ? a.head : static_cast<int>(a.flat())), double(a.out),
            false);
    std::copy(params, params + L.total, avg);
    std::fill(grad, grad + L.total, 0.0f);
    std::fill(m, m + L.total, 0.0f);
    std::fill(v, v + L.total, 0.0f);
    for (float* mean : {run_mean, avg_mean}) std::fill(mean, mean + bn_total, 0.0f);
    for (float* var : {run_var, avg_var}) std::fill(var, var + bn_total, 1.0f);
    steps = 0;
    calibration_frames = 0;
    int8_ready = false;
  }

  bool averaging() const { return o.optimizer.ema > 0.0f; }
  const float* inference_weights() const { return averaging() ? avg : params; }
  float* inference_mean() const { return averaging() ? avg_mean : run_mean; }
  float* inference_var() const { return averaging() ? avg_var : run_var; }

  void check_sizes(std::size_t bytes, int n, std::size_t targets) const {
    if (n < 1 || n > o.batch) {
      throw std::invalid_argument("nn::ConvNet: batch of " + std::to_string(n) +
                                  ", the network takes 1 to " + std::to_string(o.batch));
    }
    if (bytes != a.input_size() * static_cast<std::size_t>(n)) {
      throw std::invalid_argument("nn::ConvNet: " + std::to_string(n) + " images have " +
                                  std::to_string(bytes) + " bytes, the network takes " +
                                  std::to_string(a.input_size()) + " each (" +
                                  std::to_string(a.in) + "x" + std::to_string(a.in) + " RGB8)");
    }
    if (targets != static_cast<std::size_t>(a.out) * static_cast<std::size_t>(n) && targets != 0) {
      throw std::invalid_argument("nn::ConvNet: " + std::to_string(targets) +
                                  " target values for " + std::to_string(n) + " samples of " +
                                  std::to_string(a.out) + " outputs");
    }
  }

  void load_input(std::span<const std::uint8_t> rgb) {
    for (std::size_t i = 0; i < rgb.size(); ++i) x[i] = norm_lut[rgb[i]];
  }

  std::size_t act_size(int l) const { return std::size_t(a.map(l)) * a.map(l) * a.channels[l]; }

  // Conv layers for n samples with weights w. training: batch statistics, and the running
  // ones (r_mean, r_var) updated; else the running statistics (folded into bn_scale/bn_shift).
  void forward_convs(int n, bool training, const float* w, float* r_mean, float* r_var) {
    for (int l = 0; l < a.layers; ++l) {
      const ConvS2Geom& g = geom[l];
      const std::size_t in_n = std::size_t(g.in_h) * g.in_w * g.in_c;
      const std::size_t out_n = act_size(l);
      const float* in = l == 0 ? x : act[l - 1];
      const int C = a.channels[l];
      const std::size_t pixels = out_n / C * static_cast<std::size_t>(n);
      // Training: each sample's normalization sums right after its convolution, while its
      // output is in cache, shifted by sample 0's channel means.
      double s1[512] = {}, s2[512] = {};
      float k_shift[512] = {};
      for (int b = 0; b < n; ++b) {
        float* zb = z[l] + out_n * b;
        k.forward(g, in + in_n * b, w + L.conv_w[l].at, zb);
        if (!training) continue;
        if (b == 0) {
          double m0[512] = {}, unused[512] = {};
          shifted_sums(zb, out_n / C, C, k_shift, m0, unused);
          for (int c = 0; c < C; ++c) k_shift[c] = static_cast<float>(m0[c] / double(out_n / C));
        }
        shifted_sums(zb, out_n / C, C, k_shift, s1, s2);
      }
      float* mean = batch_mean + bn_at[l];
      float* invstd = batch_invstd + bn_at[l];
      const float* gamma = w + L.bn_gamma[l].at;
      const float* beta = w + L.bn_beta[l].at;
      float* scale = bn_scale + bn_at[l];
      float* shift = bn_shift + bn_at[l];
      if (training) {
        const float mom = o.bn_momentum;
        for (int c = 0; c < C; ++c) {
          const double d_mean = s1[c] / double(pixels);
          mean[c] = static_cast<float>(k_shift[c] + d_mean);
          const double var = std::max(0.0, s2[c] / double(pixels) - d_mean * d_mean);
          invstd[c] = static_cast<float>(1.0 / std::sqrt(var + kBnEpsilon));
          const double unbiased = pixels > 1 ? var * double(pixels) / double(pixels - 1) : var;
          r_mean[bn_at[l] + c] = (1.0f - mom) * r_mean[bn_at[l] + c] + mom * mean[c];
          r_var[bn_at[l] + c] =
              (1.0f - mom) * r_var[bn_at[l] + c] + mom * static_cast<float>(unbiased);
          scale[c] = gamma[c] * invstd[c];
          shift[c] = beta[c] - mean[c] * scale[c];
        }
      } else {
        for (int c = 0; c < C; ++c) {
          scale[c] = gamma[c] / std::sqrt(r_var[bn_at[l] + c] + kBnEpsilon);
          shift[c] = beta[c] - r_mean[bn_at[l] + c] * scale[c];
        }
      }
      for (std::size_t p = 0; p < pixels; ++p) {
        const float* zp = z[l] + p * C;
        float* ap = act[l] + p * C;
        for (int c = 0; c < C; ++c) ap[c] = std::max(0.0f, zp[c] * scale[c] + shift[c]);
      }
    }
  }

  void forward_head(int n, const float* w) {
    const float* flat = act[a.layers - 1];
    const int F = static_cast<int>(a.flat());
    const float* top = flat;
    int top_n = F;
    if (a.head > 0) {
      dense_forward(n, F, a.head, flat, w + L.head_w.at, w + L.head_b.at, head_pre);
      for (std::size_t i = 0; i < std::size_t(n) * a.head; ++i)
        head_act[i] = std::max(0.0f, head_pre[i]);
      top = head_act;
      top_n = a.head;
    }
    dense_forward(n, top_n, a.out, top, w + L.out_w.at, w + L.out_b.at, out);
    for (std::size_t i = 0; i < std::size_t(n) * a.out; ++i) out[i] = sigmoid(out[i]);
  }

  void record_ranges() {
    const int slot = calibration_frames % window;
    for (int l = 0; l < a.layers; ++l) {
      const float* p = act[l];
      act_max[slot][l] = *std::max_element(p, p + act_size(l));
    }
    act_max[slot][a.layers] = a.head > 0 ? *std::max_element(head_act, head_act + a.head) : 0.0f;
    ++calibration_frames;
  }

  float loss_and_gradient(int n, const float* target) {
    double sum = 0.0;
    const float scale = 1.0f / (static_cast<float>(a.out) * static_cast<float>(n));
    for (int b = 0; b < n; ++b) {
      for (int j = 0; j < a.out; ++j) {
        const std::size_t i = std::size_t(b) * a.out + j;
        const float e = out[i] - target[i];
        sum += double(e) * e;
        const float s = scale * output_weight[j];
        d_logit[i] = o.loss == Loss::kMse ? 2.0f * e * s * out[i] * (1.0f - out[i]) : e * s;
      }
    }
    return static_cast<float>(sum / (double(n) * a.out));
  }

  void backward(int n) {
    const float* w = params;
    const int F = static_cast<int>(a.flat());
    float* d_flat = d_act;  // the gradient of the last conv layer's output
    if (a.head > 0) {
      dense_backward(n, a.head, a.out, head_act, w + L.out_w.at, d_logit, grad + L.out_w.at,
                     grad + L.out_b.at, d_head);
      for (std::size_t i = 0; i < std::size_t(n) * a.head; ++i) {
        if (!(head_pre[i] > 0.0f)) d_head[i] = 0.0f;
      }
      dense_backward(n, F, a.head, act[a.layers - 1], w + L.head_w.at, d_head, grad + L.head_w.at,
                     grad + L.head_b.at, d_flat);
    } else {
      dense_backward(n, F, a.out, act[a.layers - 1], w + L.out_w.at, d_logit, grad + L.out_w.at,
                     grad + L.out_b.at, d_flat);
    }
    for (int l = a.layers - 1; l >= 0; --l) {
      const ConvS2Geom& g = geom[l];
      const int C = a.channels[l];
      const std::size_t out_n = act_size(l);
      const std::size_t pixels = out_n / C * static_cast<std::size_t>(n);
      const float* mean = batch_mean + bn_at[l];
      const float* invstd = batch_invstd + bn_at[l];
      const float* gamma = w + L.bn_gamma[l].at;
      // Through ReLU (d_act in place), then batch norm: d_gamma, d_beta, d_z.
      double dg[512] = {}, db[512] = {};
      relu_and_norm_sums(d_act, act[l], z[l], pixels, C, mean, invstd, dg, db);
      float* g_gamma = grad + L.bn_gamma[l].at;
      float* g_beta = grad + L.bn_beta[l].at;
      float coef_a[512], coef_b[512], coef_c[512];
      const auto N = static_cast<float>(pixels);
      for (int c = 0; c < C; ++c) {
        g_gamma[c] += static_cast<float>(dg[c]);
        g_beta[c] += static_cast<float>(db[c]);
        // d_z = gamma invstd (d_y - mean(d_y) - xhat mean(d_y xhat))
        coef_a[c] = gamma[c] * invstd[c];
        coef_b[c] = static_cast<float>(db[c]) / N;
        coef_c[c] = static_cast<float>(dg[c]) / N;
      }
      for (std::size_t p = 0; p < pixels; ++p) {
        const float* dp = d_act + p * C;
        const float* zp = z[l] + p * C;
        float* dz = d_z + p * C;
        for (int c = 0; c < C; ++c) {
          const float xhat = (zp[c] - mean[c]) * invstd[c];
          dz[c] = coef_a[c] * (dp[c] - coef_b[c] - xhat * coef_c[c]);
        }
      }
      const std::size_t in_n = std::size_t(g.in_h) * g.in_w * g.in_c;
      const float* in = l == 0 ? x : act[l - 1];
      for (int b = 0; b < n; ++b) {
        k.backward_weights(g, in + in_n * b, d_z + out_n * b, grad + L.conv_w[l].at);
      }
      if (l > 0) {
        transpose_weights(g, w + L.conv_w[l].at, w_t);
        for (int b = 0; b < n; ++b) k.backward_data(g, d_z + out_n * b, w_t, d_act + in_n * b);
      }
    }
  }

  void update() {
    ++steps;
    const OptimizerConfig& c = o.optimizer;
    auto step = [&](const ConvNetLayout::Tensor& t) {
      if (t.n == 0) return;
      optimizer_step(c, steps, params + t.at, grad + t.at, m + t.at, v + t.at, t.n, t.decay);
    };
    for (int l = 0; l < a.layers; ++l) {
      step(L.conv_w[l]);
      step(L.bn_gamma[l]);
      step(L.bn_beta[l]);
    }
    step(L.head_w);
    step(L.head_b);
    step(L.out_w);
    step(L.out_b);
    if (c.ema > 0.0f) {
      average_weights(c.ema, steps, params, avg, L.total);
    } else {  // the "averaged" state is the trained one: a file reads the same either way
      std::copy(params, params + L.total, avg);
      std::copy(run_mean, run_mean + bn_total, avg_mean);
      std::copy(run_var, run_var + bn_total, avg_var);
    }
  }

  float train_batch(std::span<const std::uint8_t> rgb, std::span<const float> target, int n) {
    check_sizes(rgb.size(), n, target.size());
    for (const float t : target) {
      if (!std::isfinite(t)) throw std::invalid_argument("nn::ConvNet: target is not finite");
    }
    load_input(rgb);
    forward_convs(n, true, params, run_mean, run_var);
    forward_head(n, params);
    const float loss = loss_and_gradient(n, target.data());
    std::fill(grad, grad + L.total, 0.0f);
    backward(n);
    update();
    // The averaged weights see other activations than the trained ones: their normalization
    // statistics are measured on the same batch, with those weights.
    if (averaging()) forward_convs(n, true, avg, avg_mean, avg_var);
    return loss;
  }
};

ConvNet::ConvNet(const ConvNetArch& arch, const ConvNetOptions& options)
    : s_(std::make_unique<Storage>(arch, options)) {}

ConvNet::~ConvNet() = default;

const ConvNetArch& ConvNet::arch() const {
  return s_->a;
}
const ConvNetOptions& ConvNet::options() const {
  return s_->o;
}

void ConvNet::forward(std::span<const std::uint8_t> rgb, std::span<float> out) {
  s_->check_sizes(rgb.size(), 1, 0);
  if (out.size() < static_cast<std::size_t>(s_->a.out)) {
    throw std::invalid_argument("nn::ConvNet::forward: output span too small");
  }
  s_->load_input(rgb);
  const float* w = s_->inference_weights();
  s_->forward_convs(1, false, w, s_->inference_mean(), s_->inference_var());
  s_->forward_head(1, w);
  s_->record_ranges();
  std::copy(s_->out, s_->out + s_->a.out, out.data());
}

void ConvNet::forward_int8(std::span<const std::uint8_t> rgb, std::span<float> out) {
  if (!s_->int8_ready) {
    throw std::logic_error("nn::ConvNet::forward_int8: refresh_int8() has not been called");
  }
  s_->check_sizes(rgb.size(), 1, 0);
  if (out.size() < static_cast<std::size_t>(s_->a.out)) {
    throw std::invalid_argument("nn::ConvNet::forward_int8: output span too small");
  }
  s_->int8.forward(rgb, out);
}

float ConvNet::train_batch(std::span<const std::uint8_t> rgb, std::span<const float> target,
                           int n) {
  return s_->train_batch(rgb, target, n);
}

void ConvNet::refresh_int8() {
  Storage& s = *s_;
  if (s.calibration_frames == 0) {
    throw std::logic_error(
        "nn::ConvNet::refresh_int8: no activation ranges yet (run forward first)");
  }
  std::array<float, kMaxConvLayers + 1> ranges{};
  const int filled = std::min(s.calibration_frames, s.window);
  for (int i = 0; i < filled; ++i) {
    for (int l = 0; l <= s.a.layers; ++l) ranges[l] = std::max(ranges[l], s.act_max[i][l]);
  }
  // Fold the running normalization into each convolution: scale per output channel, shift as
  // its bias.
  const float* w = s.inference_weights();
  for (int l = 0; l < s.a.layers; ++l) {
    for (int c = 0; c < s.a.channels[l]; ++c) {
      const std::size_t i = s.bn_at[l] + c;
      s.bn_scale[i] = w[s.L.bn_gamma[l].at + c] / std::sqrt(s.inference_var()[i] + kBnEpsilon);
      s.bn_shift[i] = w[s.L.bn_beta[l].at + c] - s.inference_mean()[i] * s.bn_scale[i];
    }
  }
  s.int8.refresh(s.L, w, s.bn_scale, s.bn_shift, s.bn_at.data(), ranges.data());
  s.int8_ready = true;
}

bool ConvNet::copy_weights_from(const ConvNet& other) {
  if (&other == this) return true;
  if (!(other.s_->a == s_->a)) return false;
  Storage& s = *s_;
  const Storage& src = *other.s_;
  const float* w = src.inference_weights();
  std::copy(w, w + s.L.total, s.params);
  std::copy(w, w + s.L.total, s.avg);
  for (float* mean : {s.run_mean, s.avg_mean}) {
    std::copy(src.inference_mean(), src.inference_mean() + s.bn_total, mean);
  }
  for (float* var : {s.run_var, s.avg_var}) {
    std::copy(src.inference_var(), src.inference_var() + s.bn_total, var);
  }
  s.calibration_frames = std::max(s.calibration_frames, src.calibration_frames);
  const int filled = std::min(s.calibration_frames, s.window);
  for (int i = 0; i < filled; ++i) {
    for (int l = 0; l <= s.a.layers; ++l) s.act_max[i][l] = src.act_max[i % src.window][l];
  }
  return true;
}

std::optional<WeightsError> ConvNet::save(const std::string& path) const {
  const Storage& s = *s_;
  ConvNetState st{s.params,
                  s.avg,
                  s.m,
                  s.v,
                  s.run_mean,
                  s.run_var,
                  s.avg_mean,
                  s.avg_var,
                  s.L.total,
                  s.bn_total,
                  const_cast<std::uint64_t*>(&s.steps)};
  return save_convnet(path, s.a, st);
}

std::optional<WeightsError> ConvNet::load(const std::string& path) {
  Storage& s = *s_;
  ConvNetState st{s.params,   s.avg,     s.m,       s.v,        s.run_mean, s.run_var,
                  s.avg_mean, s.avg_var, s.L.total, s.bn_total, &s.steps};
  if (auto e = load_convnet(path, s.a, st)) return e;
  s.int8_ready = false;
  return std::nullopt;
}

std::uint64_t ConvNet::train_steps() const {
  return s_->steps;
}
Isa ConvNet::isa() const {
  return s_->isa;
}
std::size_t ConvNet::arena_bytes() const {
  return s_->arena.capacity();
}
std::span<float> ConvNet::params() {
  return {s_->params, s_->L.total};
}
std::span<const float> ConvNet::inference_params() const {
  return {s_->inference_weights(), s_->L.total};
}

}  // namespace bcnav::fw::nn
