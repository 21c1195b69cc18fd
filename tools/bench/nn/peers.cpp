#include "tools/bench/nn/peers.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "firmware_like/nn/convnet/convnet_arch.hpp"

namespace bcnav::tools::bench {
namespace {

#ifdef BCNAV_PEERS_BUILT
constexpr bool kBuilt = true;
const char* const kOpencvExe = BCNAV_PEER_OPENCV_EXE;
const char* const kTorchExe = BCNAV_PEER_TORCH_EXE;
const char* const kTorchConvExe = BCNAV_PEER_TORCH_CONV_EXE;
const char* const kLibDir = BCNAV_PEER_LIBDIR;      // e.g. /usr/lib/x86_64-linux-gnu
const char* const kJemalloc = BCNAV_PEER_JEMALLOC;  // libjemalloc.so.2, or "" if not found
#else
constexpr bool kBuilt = false;
const char* const kOpencvExe = "";
const char* const kTorchExe = "";
const char* const kTorchConvExe = "";
const char* const kLibDir = "";
const char* const kJemalloc = "";
#endif

bool exists(const std::string& path) {
  return !path.empty() && access(path.c_str(), R_OK) == 0;
}

// The peer program: where the build put it, else next to this program (if it was moved).
std::string peer_exe(const char* built) {
  if (exists(built)) return built;
  char self[4096];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) return built;
  std::string dir(self, static_cast<std::size_t>(n));
  dir = dir.substr(0, dir.rfind('/') + 1);
  const std::string b = built;
  const std::string there = dir + b.substr(b.rfind('/') + 1);
  return exists(there) ? there : b;
}

struct Variant {
  TorchVariant id;
  std::vector<std::string> env;  // NAME=value, set for the child only
  std::string missing;           // non-empty: what is not installed for this variant
};

// The thread count everywhere: libtorch calls at::set_num_threads itself, but OpenBLAS
// (pthread build) and OpenMP take their thread count from the environment.
std::vector<std::string> thread_env(int threads) {
  const std::string n = std::to_string(threads);
  return {"OMP_NUM_THREADS=" + n, "OPENBLAS_NUM_THREADS=" + n, "MKL_NUM_THREADS=" + n};
}

std::vector<Variant> variants() {
  const std::string lib = kLibDir;
  const std::string ref = lib + "/blas:" + lib + "/lapack";
  const std::string openblas = lib + "/openblas-pthread";
  const std::string je = kJemalloc;
  const std::string no_decay = "MALLOC_CONF=dirty_decay_ms:-1,muzzy_decay_ms:-1";
  const std::string no_mmap =
      "GLIBC_TUNABLES=glibc.malloc.mmap_threshold=1073741824:glibc.malloc.trim_threshold="
      "4294967295";
  std::string miss_ref = exists(lib + "/blas/libblas.so.3") ? "" : "reference BLAS (libblas3)";
  std::string miss_ob = exists(openblas + "/libblas.so.3") ? "" : "OpenBLAS (libopenblas0-pthread)";
  std::string miss_je = exists(je) ? "" : "jemalloc (libjemalloc2)";
  auto both = [](const std::string& a, const std::string& b) {
    return a.empty() ? b : b.empty() ? a : a + ", " + b;
  };
  return {
      {{"torch-refblas",
        "reference BLAS/LAPACK, glibc malloc: what `apt install libtorch-dev` alone gives"},
       {"LD_LIBRARY_PATH=" + ref},
       miss_ref},
      {{"torch-openblas", "OpenBLAS (pthread build, 1 thread), glibc malloc"},
       {"LD_LIBRARY_PATH=" + openblas},
       miss_ob},
      {{"torch-openblas-jemalloc", "OpenBLAS + LD_PRELOAD jemalloc (default settings)"},
       {"LD_LIBRARY_PATH=" + openblas, "LD_PRELOAD=" + je},
       both(miss_ob, miss_je)},
      {{"torch-openblas-jemalloc-nodecay",
        "OpenBLAS + LD_PRELOAD jemalloc, MALLOC_CONF=dirty_decay_ms:-1,muzzy_decay_ms:-1 "
        "(freed pages are kept, not returned to the OS)"},
       {"LD_LIBRARY_PATH=" + openblas, "LD_PRELOAD=" + je, no_decay},
       both(miss_ob, miss_je)},
      {{"torch-openblas-glibc-nommap",
        "OpenBLAS + glibc malloc told not to mmap/trim big blocks (GLIBC_TUNABLES): the same "
        "effect as jemalloc without decay"},
       {"LD_LIBRARY_PATH=" + openblas, no_mmap},
       miss_ob},
  };
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

Timing parse_timing(std::istringstream& in, int reps) {
  Timing t;
  if (in >> t.median_ms >> t.min_ms >> t.max_ms) {
    t.measured = true;
    t.reps = reps;
  }
  return t;
}

// Runs `exe args` under `env(1)` with the given variables (LD_PRELOAD cleared unless set) and
// parses its "bcnav-peer" lines.
PeerRun run_child(const std::string& name, const std::string& description, const std::string& exe,
                  const std::vector<std::string>& env, const std::string& args, int reps,
                  int train_reps, int threads = 1) {
  PeerRun r;
  r.name = name;
  r.description = description;
  r.threads = threads;
  std::string cmd = "env -u LD_PRELOAD -u MALLOC_CONF -u GLIBC_TUNABLES";
  std::string shown;
  const std::vector<std::string> thread_vars = thread_env(threads);
  for (const auto& e : thread_vars) shown += e + " ";
  for (const auto& e : env) shown += e + " ";
  for (const auto& e : thread_vars) cmd += " " + quote(e);
  for (const auto& e : env) cmd += " " + quote(e);
  cmd += " " + quote(exe) + " " + args + " 2>&1";
  r.command = shown + exe + " " + args;
  std::fflush(stdout);
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) {
    r.error = "could not start " + exe;
    return r;
  }
  std::string all, line;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p)) all += buf;
  const int status = pclose(p);
  std::istringstream lines(all);
  std::string other;
  while (std::getline(lines, line)) {
    std::istringstream in(line);
    std::string tag, key;
    in >> tag >> key;
    if (tag != "bcnav-peer") {
      if (!line.empty()) other += line + "\n";
      continue;
    }
    std::string rest;
    std::getline(in >> std::ws, rest);
    std::istringstream values(rest);
    if (key == "forward_ms")
      r.forward = parse_timing(values, reps);
    else if (key == "train_ms")
      r.train_step = parse_timing(values, train_reps);
    else if (key.rfind("train_ms_b", 0) == 0)
      r.train_batches.push_back(
          BatchTiming{std::atoi(key.c_str() + 10), parse_timing(values, train_reps)});
    else if (key == "framework")
      r.framework = rest;
    else if (key == "blas")
      r.blas = rest;
    else if (key == "malloc")
      r.malloc = rest;
    else if (key == "ld_preload")
      r.ld_preload = rest;
  }
  r.ok = status == 0 && r.forward.measured;
  if (!r.ok)
    r.error = "exit status " + std::to_string(status) + (other.empty() ? "" : ": " + other);
  return r;
}

bool selected(const std::string& list, const std::string& name) {
  return list == "all" || ("," + list + ",").find("," + name + ",") != std::string::npos;
}

std::string join(const std::vector<int>& v) {
  std::string s;
  for (const int x : v) s += (s.empty() ? "" : ",") + std::to_string(x);
  return s;
}

}  // namespace

bool peers_built() {
  return kBuilt;
}

std::vector<TorchVariant> torch_variants() {
  std::vector<TorchVariant> v;
  for (const auto& x : variants()) v.push_back(x.id);
  return v;
}

std::vector<PeerRun> run_peers(const PeerOptions& o) {
  std::vector<PeerRun> out;
  if (!kBuilt) return out;
  const std::string args =
      "--warmup " + std::to_string(o.warmup) + " --reps " + std::to_string(o.reps);
  if (o.opencv) {
    std::fprintf(stderr, "bcnav-bench nn: peer opencv ...\n");
    out.push_back(run_child("opencv",
                            "OpenCV dnn, DNN_BACKEND_OPENCV / DNN_TARGET_CPU, cv::setNumThreads(1)",
                            peer_exe(kOpencvExe), {}, args, o.reps, 0));
  }
  for (const auto& v : variants()) {
    if (!selected(o.torch_variants, v.id.name)) continue;
    if (!v.missing.empty()) {
      PeerRun r;
      r.name = v.id.name;
      r.description = v.id.description;
      r.error = "not installed: " + v.missing + " (tools/setup.sh --peers)";
      out.push_back(r);
      continue;
    }
    std::fprintf(stderr, "bcnav-bench nn: peer %s ...\n", v.id.name.c_str());
    out.push_back(
        run_child(v.id.name, v.id.description, peer_exe(kTorchExe), v.env, args, o.reps, o.reps));
  }
  return out;
}

std::vector<PeerRun> run_conv_peers(const ConvPeerOptions& o) {
  std::vector<PeerRun> out;
  if (!kBuilt) return out;
  const fw::nn::ConvNetArch a = fw::nn::conv_arch(8);
  std::vector<int> channels;
  for (int l = 0; l < a.layers; ++l) channels.push_back(a.channels[l]);
  const std::string args = "--warmup " + std::to_string(o.warmup) + " --reps " +
                           std::to_string(o.reps) + " --in " + std::to_string(a.in) +
                           " --channels " + join(channels) + " --head " + std::to_string(a.head) +
                           " --out " + std::to_string(a.out) + " --batches " + join(o.batches);
  for (const auto& v : variants()) {
    if (!selected(o.torch_variants, v.id.name)) continue;
    for (const int t : o.threads) {
      if (!v.missing.empty()) {
        PeerRun r;
        r.name = v.id.name;
        r.description = v.id.description;
        r.threads = t;
        r.error = "not installed: " + v.missing + " (tools/setup.sh --peers)";
        out.push_back(r);
        continue;
      }
      PeerRun ours;
      if (o.before_each) o.before_each(ours);
      std::fprintf(stderr, "bcnav-bench nn: conv peer %s, %d thread(s) ...\n", v.id.name.c_str(),
                   t);
      PeerRun r = run_child(v.id.name, v.id.description, peer_exe(kTorchConvExe), v.env,
                            args + " --threads " + std::to_string(t), o.reps, o.reps, t);
      r.ours_forward = ours.ours_forward;
      r.ours_train = ours.ours_train;
      out.push_back(r);
    }
  }
  return out;
}

}  // namespace bcnav::tools::bench
