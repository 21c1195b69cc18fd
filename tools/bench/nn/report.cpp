#include "tools/bench/nn/report.hpp"

#include <cmath>
#include <string>

#include "tools/bench/nn/conv_report.hpp"
#include "tools/bench/nn/report_format.hpp"

namespace bcnav::tools::bench {
namespace {

using fmt::blas_kind;
using fmt::fixed;
using fmt::json_str;
using fmt::json_timing;
using fmt::pct;
using fmt::ratio;

const Peak* fp32_peak(const MachineInfo& m, const std::string& isa) {
  if (isa == "avx512" && m.avx512.available) return &m.avx512;
  if (isa == "avx2" && m.avx2.available) return &m.avx2;
  if (isa == "portable" && m.sse2.available) return &m.sse2;
  return nullptr;
}
const Peak* int8_peak(const MachineInfo& m, const std::string& isa) {
  if (isa == "avx512" && m.vnni512.available) return &m.vnni512;
  return nullptr;
}
double bandwidth(const MachineInfo& m, int threads) {
  return threads >= 2 ? m.read_gbs_2t : m.read_gbs_1t;
}

struct Row {
  const char* op;
  const Timing* t;
  double amount;     // FLOP, integer ops or bytes
  const char* unit;  // "GFLOP/s", "GOP/s", "GB/s"
  double peak_rate;  // same unit, for all threads of the run; 0 = no peak
  double assumed;    // the 64 FLOP/cycle/core peak for all threads; 0 = n/a
  double floor_bytes;
};

// floor_in_cache: the weights fit in the last-level cache, so the floor is not a bound.
void print_row(std::FILE* out, const Row& row, int threads, double bw_gbs, bool floor_in_cache) {
  if (!row.t->measured) {
    std::fprintf(out, "  %-14s %3d  %10s\n", row.op, threads, "not run");
    return;
  }
  const double ms = row.t->median_ms;
  const double rate = row.amount / (ms * 1e-3) / 1e9;
  const double floor_ms = bw_gbs > 0 ? row.floor_bytes / (bw_gbs * 1e9) * 1e3 : NAN;
  std::fprintf(out, "  %-14s %3d  %10.3f %9.3f %9.3f  %8.1f %-7s %8s %8s %9s\n", row.op, threads,
               ms, row.t->min_ms, row.t->max_ms, rate, row.unit,
               pct(row.peak_rate > 0 ? rate / row.peak_rate : 0).c_str(),
               pct(row.assumed > 0 ? rate / row.assumed : 0).c_str(),
               (fixed(floor_ms, 3) + (floor_in_cache ? "*" : "")).c_str());
}

void json_peak(std::FILE* f, const char* key, const Peak& p) {
  std::fprintf(f,
               "    \"%s\": {\"available\": %s, \"gflops\": %.3f, \"per_cycle\": %.3f, "
               "\"nominal_per_cycle\": %.1f},\n",
               key, p.available ? "true" : "false", p.gflops, p.per_cycle, p.nominal_per_cycle);
}

const NetRun* find_run(const BenchResults& r, const std::string& config, int threads) {
  for (const auto& run : r.runs)
    if (run.config == config && run.threads == threads) return &run;
  return nullptr;
}

}  // namespace

void print_machine(std::FILE* out, const MachineInfo& m) {
  std::fprintf(out, "machine: %s, %d hardware threads\n", m.cpu.c_str(), m.hardware_threads);
  std::fprintf(
      out, "  clock          %.3f GHz (measured: chain of dependent integer adds, 1 cycle each)\n",
      m.clock_ghz);
  auto peak = [&](const char* name, const Peak& p, const char* what, const char* unit) {
    if (!p.available) {
      std::fprintf(out, "  %-14s not available on this CPU\n", name);
      return;
    }
    std::fprintf(out, "  %-14s %7.1f %s per core = %5.1f per cycle (nominal %g; %s)\n", name,
                 p.gflops, unit, p.per_cycle, p.nominal_per_cycle, what);
  };
  peak("FP32 AVX-512", m.avx512, "16 independent zmm FMA chains, 1 thread", "GFLOP/s");
  if (m.avx512.available)
    std::fprintf(out, "  %-14s %7.3f GHz-equivalent (the AVX-512 peak / 64 FLOP per cycle)\n", "",
                 m.avx512.gflops / MachineInfo::kAssumedFlopPerCycle);
  peak("FP32 AVX2", m.avx2, "12 independent ymm FMA chains, 1 thread", "GFLOP/s");
  peak("FP32 SSE2", m.sse2, "8 xmm mul+add chains: the most baseline x86-64 code can do",
       "GFLOP/s");
  peak("int8 VNNI-512", m.vnni512, "16 vpdpbusd chains, 2 ops per int8 MAC", "GOP/s  ");
  std::fprintf(out,
               "  issue's peak   %7.1f GFLOP/s per core = %g FP32 FLOP/cycle x %.3f GHz (assumed, "
               "column %%64F/c)\n",
               m.assumed_peak_gflops(), MachineInfo::kAssumedFlopPerCycle, m.clock_ghz);
  if (m.l3_mb > 0) std::fprintf(out, "  last-level cache %.0f MB (cpu0, sysfs)\n", m.l3_mb);
  std::fprintf(out,
               "  memory read    %.1f GB/s 1 thread (best %.1f), %.1f GB/s 2 threads (best %.1f): "
               "median of passes over %g MB\n",
               m.read_gbs_1t, m.read_gbs_1t_best, m.read_gbs_2t, m.read_gbs_2t_best, m.buffer_mb);
}

void print_runs(std::FILE* out, const BenchResults& r) {
  const MachineInfo& m = r.machine;
  std::string last_config;
  auto ratios = [&](const std::string& config) {
    std::string line = "  int8 vs float forward (speed-up):";
    std::string thr = "  2 threads vs 1 (speed-up):";
    bool any_thr = false;
    for (const auto& run : r.runs) {
      if (run.config != config) continue;
      line += " " + ratio(run.forward, run.forward_int8) + " at " + std::to_string(run.threads) +
              " thr;";
    }
    const NetRun* one = find_run(r, config, 1);
    const NetRun* two = find_run(r, config, 2);
    if (one && two) {
      any_thr = true;
      thr += " forward " + ratio(one->forward, two->forward) + ", int8 forward " +
             ratio(one->forward_int8, two->forward_int8) + ", train step " +
             ratio(one->train_step, two->train_step) + ", refresh " +
             ratio(one->refresh_int8, two->refresh_int8);
    }
    std::fprintf(out, "%s\n", line.c_str());
    if (any_thr) std::fprintf(out, "%s\n", thr.c_str());
  };
  for (const auto& run : r.runs) {
    if (run.config != last_config) {
      if (!last_config.empty()) ratios(last_config);
      last_config = run.config;
      const WorkModel& w = run.work;
      std::fprintf(out, "\n%s: %s; %.2f M parameters, isa %s\n", run.arch.c_str(),
                   run.shape.c_str(), double(run.parameters) / 1e6, run.isa.c_str());
      std::fprintf(out,
                   "  work: forward %.1f M MAC (conv1 %.1f, conv2 %.1f, dense1 %.1f, dense2 %.3f); "
                   "train step 3 x forward - conv1 = %.1f M MAC; dense1 %.1f MB float\n",
                   w.forward_macs / 1e6, w.conv1_macs / 1e6, w.conv2_macs / 1e6,
                   w.dense1_macs / 1e6, w.dense2_macs / 1e6, w.train_macs / 1e6,
                   w.dense1_weights * 4 / 1e6);
      std::fprintf(out, "  %-14s %3s  %10s %9s %9s  %16s %8s %8s %9s\n", "operation", "thr",
                   "median ms", "min ms", "max ms", "rate", "%peak", "%64F/c", "floor ms");
    }
    const Peak* fp = fp32_peak(m, run.isa);
    const Peak* i8 = int8_peak(m, run.isa);
    const double t = run.threads;
    const double assumed = m.assumed_peak_gflops() * t;
    const double bw = bandwidth(m, run.threads);
    const WorkModel& w = run.work;
    const Row rows[] = {
        {"forward float", &run.forward, w.forward_flop(), "GFLOP/s", fp ? fp->gflops * t : 0,
         assumed, w.forward_float_bytes()},
        {"forward int8", &run.forward_int8, w.forward_flop(), "GOP/s", i8 ? i8->gflops * t : 0, 0,
         w.forward_int8_bytes()},
        {"train step", &run.train_step, w.train_flop(), "GFLOP/s", fp ? fp->gflops * t : 0, assumed,
         w.train_bytes()},
        {"refresh int8", &run.refresh_int8, w.refresh_bytes(), "GB/s", bw, 0, w.refresh_bytes()},
    };
    const bool in_cache = m.l3_mb > 0 && w.forward_float_bytes() / (1 << 20) < m.l3_mb;
    for (const Row& row : rows) print_row(out, row, run.threads, bw, in_cache);
  }
  if (!last_config.empty()) ratios(last_config);
  std::fprintf(
      out,
      "\n  median/min/max over %d repetitions after %d warm-up calls. %%peak: of the measured "
      "peak of the ISA used x threads\n  (int8: VNNI peak; refresh: of the read bandwidth). "
      "%%64F/c: of the issue's 64 FLOP/cycle/core. floor ms: dense1's\n  weight traffic at "
      "the measured read bandwidth (a lower bound; see docs/benchmarks.md).\n",
      r.reps, r.warmup);
  if (m.l3_mb > 0)
    std::fprintf(
        out, "  *: dense1 fits in the %.0f MB last-level cache, so the floor is no bound there.\n",
        m.l3_mb);
}

void print_peers(std::FILE* out, const BenchResults& r) {
  if (!r.peers_built) {
    std::fprintf(
        out, "\npeers: not built (configure with -DBCNAV_PEERS=ON after tools/setup.sh --peers)\n");
    return;
  }
  if (r.peers.empty()) return;
  const NetRun* ours = find_run(r, "paper", 1);
  std::fprintf(out,
               "\npeers: paper_arch(8), batch 1, 1 thread, float32 (each in its own process)\n");
  if (ours) {
    std::fprintf(out,
                 "  ours (bcnav_nn, isa %s): forward float %.3f ms, forward int8 %.3f ms, train "
                 "step %.3f ms\n",
                 ours->isa.c_str(), ours->forward.median_ms, ours->forward_int8.median_ms,
                 ours->train_step.median_ms);
  } else {
    std::fprintf(out,
                 "  (paper at 1 thread not run: no ratios; use --config paper|all --threads 1)\n");
  }
  std::fprintf(out, "  %-34s %11s %11s   %-30s %s\n", "peer", "forward ms", "train ms",
               "peer/ours: fwd, fwd-int8, train", "blas / malloc");
  for (const auto& p : r.peers) {
    if (!p.ok) {
      std::fprintf(out, "  %-34s %s\n", p.name.c_str(), p.error.c_str());
      continue;
    }
    std::string ratios = "-";
    if (ours) {
      ratios = ratio(p.forward, ours->forward) + ", " + ratio(p.forward, ours->forward_int8) +
               ", " + ratio(p.train_step, ours->train_step);
    }
    std::fprintf(out, "  %-34s %11.3f %11s   %-30s %s / %s\n", p.name.c_str(), p.forward.median_ms,
                 p.train_step.measured ? fixed(p.train_step.median_ms, 3).c_str() : "-",
                 ratios.c_str(), blas_kind(p.blas).c_str(),
                 p.malloc.find("jemalloc") != std::string::npos ? "jemalloc" : p.malloc.c_str());
  }
  std::fprintf(out, "  how each peer ran:\n");
  for (const auto& p : r.peers)
    std::fprintf(out, "    %-32s %s\n      %s\n", p.name.c_str(), p.description.c_str(),
                 p.command.empty() ? "-" : p.command.c_str());
  std::fprintf(
      out,
      "  peer/ours > 1: ours is faster. Peers time the model only (float NCHW input tensor ready); "
      "ours includes the RGB8 conversion.\n");
}

bool write_json(const std::string& path, const BenchResults& r) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return false;
  const MachineInfo& m = r.machine;
  std::fprintf(f,
               "{\n  \"machine\": {\n    \"cpu\": %s,\n    \"hardware_threads\": %d,\n    "
               "\"clock_ghz\": %.4f,\n",
               json_str(m.cpu).c_str(), m.hardware_threads, m.clock_ghz);
  json_peak(f, "fp32_avx512", m.avx512);
  json_peak(f, "fp32_avx2", m.avx2);
  json_peak(f, "fp32_sse2", m.sse2);
  json_peak(f, "int8_vnni512", m.vnni512);
  std::fprintf(
      f,
      "    \"assumed_flop_per_cycle\": %g,\n    \"assumed_peak_gflops\": %.3f,\n"
      "    \"read_gbs_1t\": %.3f,\n    \"read_gbs_2t\": %.3f,\n    \"read_gbs_1t_best\": %.3f,\n"
      "    \"read_gbs_2t_best\": %.3f,\n    \"buffer_mb\": %g,\n    \"l3_mb\": %g\n  },\n",
      MachineInfo::kAssumedFlopPerCycle, m.assumed_peak_gflops(), m.read_gbs_1t, m.read_gbs_2t,
      m.read_gbs_1t_best, m.read_gbs_2t_best, m.buffer_mb, m.l3_mb);
  std::fprintf(f, "  \"isa_requested\": %s,\n  \"reps\": %d,\n  \"warmup\": %d,\n  \"runs\": [",
               json_str(r.isa_requested).c_str(), r.reps, r.warmup);
  for (std::size_t i = 0; i < r.runs.size(); ++i) {
    const NetRun& n = r.runs[i];
    const WorkModel& w = n.work;
    std::fprintf(f,
                 "%s\n    {\"config\": %s, \"arch\": %s, \"isa\": %s, \"threads\": %d, "
                 "\"parameters\": %zu,\n"
                 "     \"forward_macs\": %.0f, \"train_macs\": %.0f, \"conv1_macs\": %.0f, "
                 "\"conv2_macs\": %.0f, "
                 "\"dense1_macs\": %.0f, \"dense2_macs\": %.0f,\n     ",
                 i ? "," : "", json_str(n.config).c_str(), json_str(n.arch).c_str(),
                 json_str(n.isa).c_str(), n.threads, n.parameters, w.forward_macs, w.train_macs,
                 w.conv1_macs, w.conv2_macs, w.dense1_macs, w.dense2_macs);
    json_timing(f, "forward", n.forward, true);
    json_timing(f, "forward_int8", n.forward_int8, true);
    std::fprintf(f, "\n     ");
    json_timing(f, "train_step", n.train_step, true);
    json_timing(f, "refresh_int8", n.refresh_int8, false);
    std::fprintf(f, "}");
  }
  std::fprintf(f, "\n  ],\n  \"peers_built\": %s,\n  \"peers\": [",
               r.peers_built ? "true" : "false");
  for (std::size_t i = 0; i < r.peers.size(); ++i) {
    const PeerRun& p = r.peers[i];
    std::fprintf(
        f,
        "%s\n    {\"name\": %s, \"ok\": %s, \"error\": %s, \"framework\": %s, \"blas\": %s, "
        "\"malloc\": %s, \"ld_preload\": %s,\n     \"description\": %s,\n     \"command\": %s,\n   "
        "  ",
        i ? "," : "", json_str(p.name).c_str(), p.ok ? "true" : "false", json_str(p.error).c_str(),
        json_str(p.framework).c_str(), json_str(p.blas).c_str(), json_str(p.malloc).c_str(),
        json_str(p.ld_preload).c_str(), json_str(p.description).c_str(),
        json_str(p.command).c_str());
    json_timing(f, "forward", p.forward, true);
    json_timing(f, "train_step", p.train_step, false);
    std::fprintf(f, "}");
  }
  std::fprintf(f, "\n  ],\n");
  json_conv(f, r);
  std::fprintf(f, "}\n");
  return std::fclose(f) == 0;
}

}  // namespace bcnav::tools::bench
