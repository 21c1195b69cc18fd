#include "tools/bench/nn/conv_report.hpp"

#include <string>

#include "tools/bench/nn/report_format.hpp"

namespace bcnav::tools::bench {
namespace {

using fmt::fixed;
using fmt::json_str;
using fmt::json_timing;
using fmt::pct;
using fmt::ratio;

// The FP32 peak of the ISA the conv kernels were compiled for (the ConvNet has no AVX-512
// kernels: conv_kernels_for gives AVX2 for both).
const Peak* kernel_peak(const MachineInfo& m, const std::string& kernels) {
  if (kernels == "avx2" && m.avx2.available) return &m.avx2;
  if (kernels == "portable" && m.sse2.available) return &m.sse2;
  return nullptr;
}

const ConvRun* find_conv(const BenchResults& r, int threads) {
  for (const auto& run : r.conv_runs)
    if (run.threads == threads) return &run;
  return nullptr;
}

const BatchTiming* find_batch(const std::vector<BatchTiming>& v, int batch) {
  for (const auto& t : v)
    if (t.batch == batch && t.update.measured) return &t;
  return nullptr;
}

// One row: per-call times, the per-sample time and the rate of `flop` per call.
void print_row(std::FILE* out, const char* op, const std::string& batch, const Timing& t,
               double samples, double flop, double peak_gflops) {
  if (!t.measured) {
    std::fprintf(out, "  %-14s %5s  %10s\n", op, batch.c_str(), "not run");
    return;
  }
  const double rate = flop > 0 ? flop / (t.median_ms * 1e-3) / 1e9 : 0;
  std::fprintf(out, "  %-14s %5s  %10.3f %9.3f %9.3f  %13s  %8s %7s\n", op, batch.c_str(),
               t.median_ms, t.min_ms, t.max_ms,
               samples > 0 ? fixed(t.median_ms / samples, 4).c_str() : "-",
               flop > 0 ? fixed(rate, 1).c_str() : "-",
               pct(peak_gflops > 0 ? rate / peak_gflops : 0).c_str());
}

std::string us(const Timing& t) {
  return t.measured ? fixed(t.median_ms * 1e3, 1) : std::string("-");
}
std::string gflops(const Timing& t, double macs) {
  return t.measured && t.median_ms > 0 ? fixed(2 * macs / (t.median_ms * 1e-3) / 1e9, 1)
                                       : std::string("-");
}

void print_kernels(std::FILE* out, const ConvRun& run) {
  std::fprintf(out,
               "  conv kernels alone (%s, one sample, median us and GFLOP/s; the network calls "
               "each once per sample):\n",
               run.kernels.c_str());
  std::fprintf(out, "    %-5s %-16s %16s %16s %16s\n", "layer", "input > filters", "forward",
               "backward data", "backward weights");
  double sum_ms = 0;
  for (const auto& k : run.layers) {
    const std::string shape = std::to_string(k.in_hw) + "x" + std::to_string(k.in_hw) + "x" +
                              std::to_string(k.in_c) + " > " + std::to_string(k.out_c);
    auto cell = [&](const Timing& t) {
      return t.measured ? us(t) + " (" + gflops(t, k.macs) + ")" : std::string("-");
    };
    std::fprintf(out, "    %-5d %-16s %16s %16s %16s\n", k.layer + 1, shape.c_str(),
                 cell(k.forward).c_str(), cell(k.backward_data).c_str(),
                 cell(k.backward_weights).c_str());
    for (const Timing* t : {&k.forward, &k.backward_data, &k.backward_weights})
      if (t->measured) sum_ms += t->median_ms;
  }
  // The forward of a training sample runs the same kernel; its backward_data skips layer 1.
  const BatchTiming* widest = nullptr;
  for (const auto& t : run.train)
    if (t.update.measured && (!widest || t.batch > widest->batch)) widest = &t;
  std::fprintf(out, "  kernels of one training sample (forward + backward): %.4f ms", sum_ms);
  if (widest) {
    const double per = widest->per_sample_ms();
    std::fprintf(out,
                 " = %s of train_batch's %.4f ms per sample at B=%d;\n  the rest (input, batch "
                 "norm, dense layers, loss, optimizer), by difference: %.4f ms per sample\n",
                 pct(sum_ms / per).c_str(), per, widest->batch, per - sum_ms);
  } else {
    std::fprintf(out, "\n");
  }
}

}  // namespace

void print_conv_runs(std::FILE* out, const BenchResults& r) {
  const MachineInfo& m = r.machine;
  for (const auto& run : r.conv_runs) {
    const ConvWorkModel& w = run.work;
    const Peak* peak = kernel_peak(m, run.kernels);
    const double peak_gflops = peak ? peak->gflops * run.threads : 0;
    std::fprintf(out, "\n%s: %.3f M parameters, isa %s, conv kernels %s, %d thread(s)\n",
                 run.arch.c_str(), double(run.parameters) / 1e6, run.isa.c_str(),
                 run.kernels.c_str(), run.threads);
    std::string layers;
    for (int l = 0; l < fw::nn::kMaxConvLayers && w.conv_macs[l] > 0; ++l)
      layers += (layers.empty() ? "" : " ") + fixed(w.conv_macs[l] / 1e6, 3);
    std::fprintf(out,
                 "  work per sample: forward %.3f M MAC (conv layers %s; head %.3f, out %.4f); "
                 "training 3 x forward - conv1 = %.3f M MAC\n",
                 w.forward_macs / 1e6, layers.c_str(), w.head_macs / 1e6, w.out_macs / 1e6,
                 w.train_macs / 1e6);
    std::fprintf(out, "  %-14s %5s  %10s %9s %9s  %13s  %8s %7s\n", "operation", "B", "median ms",
                 "min ms", "max ms", "ms per sample", "GFLOP/s", "%peak");
    print_row(out, "forward float", "1", run.forward, 1, w.forward_flop(), peak_gflops);
    print_row(out, "forward int8", "1", run.forward_int8, 1, 0, 0);
    print_row(out, "refresh int8", "-", run.refresh_int8, 0, 0, 0);
    for (const auto& t : run.train) {
      print_row(out, "train_batch", std::to_string(t.batch), t.update, t.batch,
                w.train_flop() * t.batch, peak_gflops);
    }
    std::string speedup = "  per sample against B=1 (speed-up):";
    const BatchTiming* one = find_batch(run.train, 1);
    for (const auto& t : run.train) {
      if (!one || t.batch == 1) continue;
      speedup += " B=" + std::to_string(t.batch) + " " +
                 ratio(one->per_sample_ms(), t.per_sample_ms()) + ";";
    }
    std::fprintf(out, "%s int8 vs float forward %s\n", one ? speedup.c_str() : " ",
                 ratio(run.forward, run.forward_int8).c_str());
    print_kernels(out, run);
  }
  if (!r.conv_runs.empty()) {
    std::fprintf(out,
                 "  median/min/max over %d repetitions after %d warm-up calls; %%peak: of the "
                 "measured FP32 peak of the\n  conv kernels' ISA x threads. train_batch: one "
                 "optimizer update (AdamW) over B samples, one network per B.\n",
                 r.reps, r.warmup);
  }
}

void print_conv_peers(std::FILE* out, const BenchResults& r) {
  if (!r.peers_built || r.conv_peers.empty()) return;
  const ConvRun* ours1 = find_conv(r, 1);
  std::fprintf(out,
               "\nconv peers: libtorch, the same ConvNet, float32 (each in its own process)\n");
  if (!ours1) {
    std::fprintf(out, "  (our ConvNet at 1 thread not run: no ratios)\n");
  }
  std::fprintf(out, "  %-32s %3s %17s", "peer", "thr", "forward ms");
  std::vector<int> batches;
  for (const auto& p : r.conv_peers)
    for (const auto& t : p.train_batches) {
      bool seen = false;
      for (int b : batches) seen = seen || b == t.batch;
      if (!seen) batches.push_back(t.batch);
    }
  for (int b : batches)
    std::fprintf(out, " %19s", ("B=" + std::to_string(b) + " ms/sample").c_str());
  std::fprintf(out, "   blas / malloc\n");
  for (const auto& p : r.conv_peers) {
    if (!p.ok) {
      std::fprintf(out, "  %-32s %3d %s\n", p.name.c_str(), p.threads, p.error.c_str());
      continue;
    }
    // Against ours timed just before this peer; else our table's run (same thread count if
    // measured, else 1 thread).
    const ConvRun* ours = find_conv(r, p.threads);
    if (!ours) ours = ours1;
    const bool adjacent = p.ours_forward.measured;
    const Timing* our_fwd = adjacent ? &p.ours_forward : ours ? &ours->forward : nullptr;
    const std::vector<BatchTiming>* our_train = adjacent ? &p.ours_train
                                                : ours   ? &ours->train
                                                         : nullptr;
    auto cell = [](double peer_ms, double our_ms) {
      return fixed(peer_ms, 3) + " (" + (our_ms > 0 ? ratio(peer_ms, our_ms) : "-") + ")";
    };
    std::fprintf(
        out, "  %-32s %3d %17s", p.name.c_str(), p.threads,
        cell(p.forward.median_ms, our_fwd && our_fwd->measured ? our_fwd->median_ms : 0).c_str());
    for (int b : batches) {
      const BatchTiming* t = find_batch(p.train_batches, b);
      const BatchTiming* o = our_train ? find_batch(*our_train, b) : nullptr;
      std::fprintf(out, " %19s",
                   t ? cell(t->per_sample_ms(), o ? o->per_sample_ms() : 0).c_str() : "-");
    }
    std::fprintf(out, "   %s / %s\n", fmt::blas_kind(p.blas).c_str(),
                 fmt::malloc_kind(p.malloc).c_str());
  }
  std::fprintf(out, "  how each peer ran:\n");
  for (const auto& p : r.conv_peers)
    std::fprintf(out, "    %-32s %s\n      %s\n", p.name.c_str(), p.description.c_str(),
                 p.command.empty() ? "-" : p.command.c_str());
  std::fprintf(out, "  ours (1 thread), timed again just before each peer, ms per sample:\n");
  for (const auto& p : r.conv_peers) {
    if (!p.ours_forward.measured) continue;
    std::string line = "    before " + p.name + " " + std::to_string(p.threads) + " thr: forward " +
                       fixed(p.ours_forward.median_ms, 3);
    for (const auto& t : p.ours_train)
      line += ", B=" + std::to_string(t.batch) + " " + fixed(t.per_sample_ms(), 3);
    std::fprintf(out, "%s\n", line.c_str());
  }
  std::fprintf(out,
               "  (peer / ours) > 1: ours is faster; ours as timed just before that peer (1 "
               "thread). Peers time the model only\n  (float NCHW input ready); ours includes "
               "the RGB8 conversion.\n");
}

void json_conv(std::FILE* f, const BenchResults& r) {
  auto batches = [&](const std::vector<BatchTiming>& v) {
    std::fprintf(f, "\"train_batch\": [");
    for (std::size_t i = 0; i < v.size(); ++i) {
      std::fprintf(f, "%s{\"batch\": %d, ", i ? ", " : "", v[i].batch);
      json_timing(f, "update", v[i].update, false);
      std::fprintf(f, "}");
    }
    std::fprintf(f, "]");
  };
  std::fprintf(f, "  \"conv_runs\": [");
  for (std::size_t i = 0; i < r.conv_runs.size(); ++i) {
    const ConvRun& c = r.conv_runs[i];
    std::fprintf(f,
                 "%s\n    {\"arch\": %s, \"isa\": %s, \"kernels\": %s, \"threads\": %d, "
                 "\"parameters\": %zu, \"forward_macs\": %.0f, \"train_macs_per_sample\": %.0f,\n"
                 "     ",
                 i ? "," : "", json_str(c.arch).c_str(), json_str(c.isa).c_str(),
                 json_str(c.kernels).c_str(), c.threads, c.parameters, c.work.forward_macs,
                 c.work.train_macs);
    json_timing(f, "forward", c.forward, true);
    json_timing(f, "forward_int8", c.forward_int8, true);
    json_timing(f, "refresh_int8", c.refresh_int8, true);
    std::fprintf(f, "\n     ");
    batches(c.train);
    std::fprintf(f, ",\n     \"kernels_per_layer\": [");
    for (std::size_t j = 0; j < c.layers.size(); ++j) {
      const ConvKernelTiming& k = c.layers[j];
      std::fprintf(f,
                   "%s\n       {\"layer\": %d, \"in_hw\": %d, \"in_c\": %d, \"out_c\": %d, "
                   "\"macs\": %.0f, ",
                   j ? "," : "", k.layer + 1, k.in_hw, k.in_c, k.out_c, k.macs);
      json_timing(f, "forward", k.forward, true);
      json_timing(f, "backward_data", k.backward_data, true);
      json_timing(f, "backward_weights", k.backward_weights, false);
      std::fprintf(f, "}");
    }
    std::fprintf(f, "]}");
  }
  std::fprintf(f, "\n  ],\n  \"conv_peers\": [");
  for (std::size_t i = 0; i < r.conv_peers.size(); ++i) {
    const PeerRun& p = r.conv_peers[i];
    std::fprintf(f,
                 "%s\n    {\"name\": %s, \"threads\": %d, \"ok\": %s, \"error\": %s, "
                 "\"framework\": %s, \"blas\": %s, \"malloc\": %s,\n     \"command\": %s,\n     ",
                 i ? "," : "", json_str(p.name).c_str(), p.threads, p.ok ? "true" : "false",
                 json_str(p.error).c_str(), json_str(p.framework).c_str(), json_str(p.blas).c_str(),
                 json_str(p.malloc).c_str(), json_str(p.command).c_str());
    json_timing(f, "forward", p.forward, true);
    batches(p.train_batches);
    std::fprintf(f, ",\n     \"ours_before\": {");
    json_timing(f, "forward", p.ours_forward, true);
    batches(p.ours_train);
    std::fprintf(f, "}}");
  }
  std::fprintf(f, "\n  ]\n");
}

}  // namespace bcnav::tools::bench
