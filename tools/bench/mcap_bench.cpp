// bcnav-bench-mcap: write and read throughput of the MCAP library (idl/mcap) on a recording
// shaped like bcnav's wire, each against a baseline of plain file I/O measured in the same run,
// so the ratio is what the MCAP framing, the CRCs and the compression cost over raw I/O.
//
// The recording: 10 s of bcnav-sim's default traffic, the CDR bytes exactly as bcnav-record
// stores them (generated types, encapsulation header included) - LaserScan and Pose2D at
// 20 Hz, CameraFrame at 10 Hz, interleaved tick by tick as the recorder receives them. The
// content is real, not synthetic: the simulation (sim_backend) drives an arc in its default
// world, and its laser (24 rays, zeros beyond `count` in the fixed 1440-float array) and
// camera render each message. Two camera sizes: 256x256, the default and what the experiment
// records (the image fills the fixed 196,608-byte array), and 64x64 (12 KiB of image, the rest
// of the array zeros) - compression ratios differ by an order of magnitude between them.
//
//   write/<camera>/fwrite    the message bytes, one fwrite() each, to a FILE with a 1 MiB
//                            buffer (the writer's chunk size), then fclose
//   write/<camera>/<c>       mcap::Writer with compression c (none, lz4, zstd) and the
//                            recorder's defaults (1 MiB / 1 s chunks), schemas, channels,
//                            every message, close (summary and footer)
//   read/<camera>/read_crc32 the baseline's file read in 1 MiB blocks with zlib's crc32 over
//                            them (the CRC the library uses)
//   read/<camera>/<c>        mcap::Reader::read() over the file write/<camera>/<c> makes: the
//                            linear scan with every CRC checked and every chunk decompressed;
//                            the messages are counted and the file must be undamaged
//
// Neither side calls fsync (bcnav-record does not either: it fflush()es each chunk), so writes
// end in the page cache, and reads come from it: the files were written just before. Every
// rate is in bytes of messages (the CDR) per second, so the ratios compare the same work. A
// benchmark, not a test: it prints figures and never fails on speed; it exits 1 if a benchmark
// failed (an I/O error, a damaged file, a message lost).
#include <bcnav_msgs/CameraFramePubSubTypes.h>
#include <bcnav_msgs/LaserScanPubSubTypes.h>
#include <bcnav_msgs/Pose2DPubSubTypes.h>
#include <benchmark/benchmark.h>
#include <fastdds/rtps/common/SerializedPayload.h>
#include <malloc.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "idl/mcap/mcap.hpp"
#include "idl/wire/schema_text.hpp"
#include "idl/wire/topics.hpp"
#include "sim_backend/simulation/simulation.hpp"

namespace {

namespace fs = std::filesystem;
using bcnav::mcap::Compression;

constexpr double kRecordingS = 10.0;
// The writer's default chunk size; the baselines move their bytes in blocks of the same size.
constexpr std::size_t kBlock = 1u << 20;
// Log times are CLOCK_REALTIME in a recording: start them at a plausible one.
constexpr std::uint64_t kEpochNs = 1'760'000'000'000'000'000ull;

constexpr std::array<bcnav::wire::TopicId, 3> kTopics = {
    bcnav::wire::TopicId::kScan, bcnav::wire::TopicId::kPose, bcnav::wire::TopicId::kCamera};

struct Message {
  std::uint8_t topic = 0;  // index into kTopics
  std::uint32_t sequence = 0;
  std::uint64_t log_ns = 0;
  std::uint64_t publish_ns = 0;
  std::vector<std::uint8_t> cdr;
};

struct Workload {
  int camera_side = 0;
  std::vector<Message> messages;
  std::uint64_t bytes = 0;  // sum of the messages' CDR sizes
  std::array<std::uint64_t, kTopics.size()> count{};
  std::array<std::uint64_t, kTopics.size()> size{};  // CDR size of one message of each topic
};

template <typename PubSub, typename Sample>
std::vector<std::uint8_t> to_cdr(Sample& s) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  if (!type.serialize(&s, &payload)) {
    throw std::runtime_error("CDR serialization failed");
  }
  return {payload.data, payload.data + payload.length};
}

// 10 s of what bcnav-sim publishes at its defaults, driving a 0.3 m/s arc of 1.2 m radius
// about the default world's centre (clear of the walls), in the order the recorder gets it.
Workload make_workload(int camera_side) {
  using namespace bcnav;
  sim::SimConfig sc;
  sc.camera.width = camera_side;
  sc.camera.height = camera_side;
  sim::Simulation sim(sc);
  sim.command(0.3, 0.25);
  Workload w;
  w.camera_side = camera_side;
  std::vector<float> ranges(static_cast<std::size_t>(sc.laser.rays));
  std::vector<std::uint8_t> rgb(sim.camera().bytes());
  // Heap-allocated: a CameraFrame is 196 KB.
  auto scan = std::make_unique<msg::LaserScan>();
  auto pose = std::make_unique<msg::Pose2D>();
  auto frame = std::make_unique<msg::CameraFrame>();
  std::array<std::uint32_t, kTopics.size()> seq{};
  auto add = [&](std::uint8_t topic, std::uint64_t delay_ns, std::vector<std::uint8_t> cdr) {
    const std::uint64_t stamp = kEpochNs + static_cast<std::uint64_t>(sim.stamp_ns());
    w.bytes += cdr.size();
    ++w.count[topic];
    w.size[topic] = cdr.size();
    w.messages.push_back({topic, seq[topic]++, stamp + delay_ns, stamp, std::move(cdr)});
  };
  const auto ticks = static_cast<int>(kRecordingS * sc.rate_hz);
  for (int t = 0; t < ticks; ++t) {
    sim.scan(ranges);
    const sim::RobotState st = sim.state();
    scan->header().stamp_ns(sim.stamp_ns());
    scan->header().seq(seq[0]);
    scan->angle_min_rad(0.0f);
    scan->angle_increment_rad(static_cast<float>(sim.laser().angle_increment()));
    scan->range_min_m(static_cast<float>(sc.laser.range_min_m));
    scan->range_max_m(static_cast<float>(sc.laser.range_max_m));
    scan->count(static_cast<std::uint32_t>(ranges.size()));
    std::copy(ranges.begin(), ranges.end(), scan->ranges_m().begin());
    add(0, 300'000, to_cdr<msg::LaserScanPubSubType>(*scan));

    pose->header().stamp_ns(sim.stamp_ns());
    pose->header().seq(seq[1]);
    pose->x_m(st.pose.x);
    pose->y_m(st.pose.y);
    pose->yaw_rad(st.pose.yaw);
    pose->forward_mps(st.forward_mps);
    pose->yaw_rate_rps(st.yaw_rate_rps);
    add(1, 350'000, to_cdr<msg::Pose2DPubSubType>(*pose));

    if (sim.camera_due()) {
      sim.render(rgb);
      frame->header().stamp_ns(sim.stamp_ns());
      frame->header().seq(seq[2]);
      frame->hfov_rad(static_cast<float>(sc.camera.hfov_rad));
      frame->width(static_cast<std::uint16_t>(camera_side));
      frame->height(static_cast<std::uint16_t>(camera_side));
      frame->step_bytes(static_cast<std::uint16_t>(camera_side * 3));
      frame->encoding(msg::ENCODING_RGB8);
      std::copy(rgb.begin(), rgb.end(), frame->data().begin());
      add(2, 1'200'000, to_cdr<msg::CameraFramePubSubType>(*frame));
    }
    sim.advance();
  }
  return w;
}

// Built on first use (the benchmark's set-up, untimed) and kept for the process.
const Workload& workload(int camera_side) {
  static std::map<int, std::unique_ptr<Workload>> cache;
  auto& w = cache[camera_side];
  if (!w) {
    w = std::make_unique<Workload>(make_workload(camera_side));
  }
  return *w;
}

// The benchmark's files, in a folder of its own under the temporary directory ($TMPDIR).
class Scratch {
 public:
  ~Scratch() { clear(); }
  std::string path(const std::string& name) {
    if (dir_.empty()) {
      dir_ = fs::temp_directory_path() / ("bcnav-bench-mcap-" + std::to_string(::getpid()));
      fs::create_directories(dir_);
    }
    return (dir_ / name).string();
  }
  void clear() {
    std::error_code ec;
    if (!dir_.empty()) {
      fs::remove_all(dir_, ec);
    }
    dir_.clear();
  }

 private:
  fs::path dir_;
};

Scratch& scratch() {
  static Scratch s;
  return s;
}

// A benchmark's file lives only while the benchmark runs, so a run that is stopped leaves one
// file behind at most.
class RemoveOnExit {
 public:
  explicit RemoveOnExit(std::string path) : path_(std::move(path)) {}
  ~RemoveOnExit() {
    std::error_code ec;
    fs::remove(path_, ec);
  }
  RemoveOnExit(const RemoveOnExit&) = delete;
  RemoveOnExit& operator=(const RemoveOnExit&) = delete;

 private:
  std::string path_;
};

std::string side_name(int side) {
  return std::to_string(side) + "x" + std::to_string(side);
}

std::string file_name(const Workload& w, const std::string& what) {
  return side_name(w.camera_side) + "_" + what;
}

[[noreturn]] void io_error(const char* what, const std::string& path) {
  throw std::runtime_error(std::string(what) + " " + path + ": " + std::strerror(errno));
}

// The baseline writer: the same bytes, no framing, through a 1 MiB stdio buffer.
void write_raw(const std::string& path, const Workload& w) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) {
    io_error("cannot open", path);
  }
  std::setvbuf(f, nullptr, _IOFBF, kBlock);
  bool ok = true;
  for (const Message& m : w.messages) {
    ok = ok && std::fwrite(m.cdr.data(), 1, m.cdr.size(), f) == m.cdr.size();
  }
  if (std::fclose(f) != 0 || !ok) {
    io_error("cannot write", path);
  }
}

void write_mcap(const std::string& path, const Workload& w, Compression c) {
  bcnav::mcap::WriterOptions o;
  o.compression = c;
  o.profile = "bcnav";
  bcnav::mcap::Writer writer(path, o);
  std::array<std::uint16_t, kTopics.size()> channel{};
  for (std::size_t i = 0; i < kTopics.size(); ++i) {
    const bcnav::wire::TopicSpec& t = bcnav::wire::spec(kTopics[i]);
    const auto schema = bcnav::wire::omgidl_schema(t.type_name);
    if (!schema) {
      throw std::runtime_error("no omgidl schema for " + std::string(t.type_name));
    }
    const auto id = writer.add_schema(std::string(t.type_name), "omgidl", std::string(*schema));
    channel[i] = writer.add_channel(id, std::string(t.name), "cdr");
  }
  for (const Message& m : w.messages) {
    writer.write(channel[m.topic], m.sequence, m.log_ns, m.publish_ns, m.cdr);
  }
  writer.close();
}

// The baseline reader: every byte of the file read in 1 MiB blocks, CRC32 over them.
std::uint32_t read_raw_crc(const std::string& path, std::vector<std::uint8_t>& block,
                           std::uint64_t& bytes) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    io_error("cannot open", path);
  }
  block.resize(kBlock);
  uLong crc = ::crc32(0L, Z_NULL, 0);
  bytes = 0;
  std::size_t n = 0;
  while ((n = std::fread(block.data(), 1, block.size(), f)) > 0) {
    crc = ::crc32(crc, block.data(), static_cast<uInt>(n));
    bytes += n;
  }
  const bool failed = std::ferror(f) != 0;
  std::fclose(f);
  if (failed) {
    io_error("cannot read", path);
  }
  return static_cast<std::uint32_t>(crc);
}

// Fails the benchmark unless the file read back whole: every message, no damage.
std::string check_read(const bcnav::mcap::Reader& r, const Workload& w, std::uint64_t messages,
                       std::uint64_t bytes) {
  if (!r.damage().empty()) {
    return "damage at " + std::to_string(r.damage().front().offset) + ": " +
           r.damage().front().what;
  }
  if (messages != w.messages.size() || bytes != w.bytes) {
    return "read " + std::to_string(messages) + " messages, " + std::to_string(bytes) +
           " bytes; wrote " + std::to_string(w.messages.size()) + ", " + std::to_string(w.bytes);
  }
  return {};
}

// Google Benchmark's rates use the thread's CPU time (the kernel's time in read/write
// included), which is the work done; the wall-clock rate also counts the time other tenants of
// a shared machine held the core, and any wait for the disk. Both are reported.
class WallClock {
 public:
  void start() { t0_ = std::chrono::steady_clock::now(); }
  void stop() { total_ += std::chrono::steady_clock::now() - t0_; }
  double seconds() const { return std::chrono::duration<double>(total_).count(); }

 private:
  std::chrono::steady_clock::time_point t0_;
  std::chrono::steady_clock::duration total_{};
};

void set_rates(benchmark::State& state, const Workload& w, const WallClock& wall,
               std::uint64_t file_bytes) {
  const double bytes = static_cast<double>(state.iterations()) * static_cast<double>(w.bytes);
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(w.bytes));
  state.counters["wall_B/s"] = wall.seconds() > 0 ? bytes / wall.seconds() : 0.0;
  state.counters["in/disk"] =
      file_bytes == 0 ? 0.0 : static_cast<double>(w.bytes) / static_cast<double>(file_bytes);
}

void BM_WriteRaw(benchmark::State& state, int side) {
  try {
    const Workload& w = workload(side);
    WallClock wall;
    const std::string path = scratch().path(file_name(w, "write.raw"));
    const RemoveOnExit remove_after(path);
    for (auto _ : state) {
      state.PauseTiming();
      fs::remove(path);  // a new file each time: no truncation of one with dirty pages
      state.ResumeTiming();
      wall.start();
      write_raw(path, w);
      wall.stop();
    }
    set_rates(state, w, wall, fs::file_size(path));
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
  }
}

void BM_WriteMcap(benchmark::State& state, int side, Compression c) {
  try {
    const Workload& w = workload(side);
    WallClock wall;
    const std::string path =
        scratch().path(file_name(w, "write_" + std::string(bcnav::mcap::name_of(c)) + ".mcap"));
    const RemoveOnExit remove_after(path);
    for (auto _ : state) {
      state.PauseTiming();
      fs::remove(path);
      state.ResumeTiming();
      wall.start();
      write_mcap(path, w, c);
      wall.stop();
    }
    set_rates(state, w, wall, fs::file_size(path));
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
  }
}

void BM_ReadRaw(benchmark::State& state, int side) {
  try {
    const Workload& w = workload(side);
    WallClock wall;
    const std::string path = scratch().path(file_name(w, "read.raw"));
    const RemoveOnExit remove_after(path);
    write_raw(path, w);
    std::vector<std::uint8_t> block;
    std::uint64_t bytes = 0;
    const std::uint32_t expected = read_raw_crc(path, block, bytes);
    for (auto _ : state) {
      wall.start();
      const std::uint32_t crc = read_raw_crc(path, block, bytes);
      wall.stop();
      if (crc != expected || bytes != w.bytes) {
        state.SkipWithError("the file read back differently");
        break;
      }
    }
    set_rates(state, w, wall, fs::file_size(path));
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
  }
}

void BM_ReadMcap(benchmark::State& state, int side, Compression c) {
  try {
    const Workload& w = workload(side);
    WallClock wall;
    const std::string path =
        scratch().path(file_name(w, "read_" + std::string(bcnav::mcap::name_of(c)) + ".mcap"));
    const RemoveOnExit remove_after(path);
    write_mcap(path, w, c);
    for (auto _ : state) {
      std::uint64_t messages = 0;
      std::uint64_t bytes = 0;
      wall.start();
      bcnav::mcap::Reader r(path);
      r.read([&](const bcnav::mcap::MessageView& m) {
        ++messages;
        bytes += m.data.size();
        return true;
      });
      wall.stop();
      if (const std::string why = check_read(r, w, messages, bytes); !why.empty()) {
        state.SkipWithError(why.c_str());
        break;
      }
    }
    set_rates(state, w, wall, fs::file_size(path));
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
  }
}

constexpr std::array<int, 2> kCameraSides = {256, 64};
constexpr std::array<Compression, 3> kCompressions = {Compression::kNone, Compression::kLz4,
                                                      Compression::kZstd};

std::string write_name(int side, const std::string& what) {
  return "write/" + side_name(side) + "/" + what;
}
std::string read_name(int side, const std::string& what) {
  return "read/" + side_name(side) + "/" + what;
}

void register_benchmarks() {
  for (int side : kCameraSides) {
    benchmark::RegisterBenchmark(write_name(side, "fwrite").c_str(), BM_WriteRaw, side)
        ->Unit(benchmark::kMillisecond);
    for (Compression c : kCompressions) {
      benchmark::RegisterBenchmark(write_name(side, std::string(bcnav::mcap::name_of(c))).c_str(),
                                   BM_WriteMcap, side, c)
          ->Unit(benchmark::kMillisecond);
    }
    benchmark::RegisterBenchmark(read_name(side, "read_crc32").c_str(), BM_ReadRaw, side)
        ->Unit(benchmark::kMillisecond);
    for (Compression c : kCompressions) {
      benchmark::RegisterBenchmark(read_name(side, std::string(bcnav::mcap::name_of(c))).c_str(),
                                   BM_ReadMcap, side, c)
          ->Unit(benchmark::kMillisecond);
    }
  }
}

// The console output as usual, plus what the summary needs: each benchmark's median (or its
// only run, with one repetition) and every failure.
class SummaryReporter : public benchmark::ConsoleReporter {
 public:
  struct Figure {
    double cpu_bytes_per_second = 0;
    double wall_bytes_per_second = 0;
    double in_per_disk = 0;
    std::int64_t repetitions = 0;
  };

  // Colours only on a terminal, as Google Benchmark's own console reporter does by default.
  SummaryReporter() : ConsoleReporter(::isatty(STDOUT_FILENO) ? OO_Color : OO_None) {}

  void ReportRuns(const std::vector<Run>& reports) override {
    ConsoleReporter::ReportRuns(reports);
    for (const Run& r : reports) {
      if (r.error_occurred) {
        failures_.push_back(r.benchmark_name() + ": " + r.error_message);
        continue;
      }
      const bool median = r.run_type == Run::RT_Aggregate && r.aggregate_name == "median";
      const bool only = r.run_type == Run::RT_Iteration && r.repetitions <= 1;
      if (!median && !only) {
        continue;
      }
      auto counter = [&](const char* name) {
        const auto it = r.counters.find(name);
        return it == r.counters.end() ? 0.0 : it->second.value;
      };
      figures_[r.run_name.str()] = {counter("bytes_per_second"), counter("wall_B/s"),
                                    counter("in/disk"), r.repetitions};
    }
  }

  const Figure* figure(const std::string& name) const {
    const auto it = figures_.find(name);
    return it == figures_.end() ? nullptr : &it->second;
  }
  bool empty() const { return figures_.empty(); }
  const std::vector<std::string>& failures() const { return failures_; }
  std::int64_t repetitions() const {
    std::int64_t n = 0;
    for (const auto& [name, f] : figures_) {
      n = std::max(n, f.repetitions);
    }
    return n;
  }

 private:
  std::map<std::string, Figure> figures_;
  std::vector<std::string> failures_;
};

// "1234" MB/s and "0.56" of the baseline, or "-" for what did not run.
std::string mbs(double bytes_per_second) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0f", bytes_per_second / 1e6);
  return buf;
}
std::string times(double value, double base) {
  if (base <= 0) {
    return "-";
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", value / base);
  return buf;
}

void print_block(const SummaryReporter& rep, const char* what, const std::string& base_name,
                 const std::string& base_label,
                 const std::function<std::string(const std::string&)>& name_of) {
  const SummaryReporter::Figure* base = rep.figure(name_of(base_name));
  bool any = base != nullptr;
  for (Compression c : kCompressions) {
    any = any || rep.figure(name_of(std::string(bcnav::mcap::name_of(c)))) != nullptr;
  }
  if (!any) {
    return;
  }
  std::printf("  %-12s %10s %6s %10s %6s %8s\n", what, "cpu MB/s", "x", "wall MB/s", "x",
              "in/disk");
  auto row = [&](const std::string& label, const SummaryReporter::Figure* f) {
    if (f == nullptr) {
      std::printf("  %-12s %10s %6s %10s %6s %8s\n", label.c_str(), "-", "-", "-", "-", "-");
      return;
    }
    char ratio[32];
    std::snprintf(ratio, sizeof ratio, "%.2f", f->in_per_disk);
    std::printf(
        "  %-12s %10s %6s %10s %6s %8s\n", label.c_str(), mbs(f->cpu_bytes_per_second).c_str(),
        base ? times(f->cpu_bytes_per_second, base->cpu_bytes_per_second).c_str() : "-",
        mbs(f->wall_bytes_per_second).c_str(),
        base ? times(f->wall_bytes_per_second, base->wall_bytes_per_second).c_str() : "-", ratio);
  };
  row(base_label, base);
  for (Compression c : kCompressions) {
    const std::string n(bcnav::mcap::name_of(c));
    row("mcap " + n, rep.figure(name_of(n)));
  }
}

// Per camera size, the medians in MB/s (10^6 bytes of messages per second), each against its
// baseline from the same run.
void print_summary(const SummaryReporter& rep, const std::string& malloc_policy) {
  if (rep.empty()) {
    return;  // --benchmark_list_tests, or a filter that matched nothing
  }
  std::printf(
      "\nMCAP throughput, medians of %lld repetition(s). MB/s: 10^6 bytes of messages (CDR) "
      "per second, on the thread's CPU time (cpu) and on the wall clock (wall); x: against the "
      "raw-I/O baseline above it, same run; in/disk: message bytes / file bytes.\n",
      static_cast<long long>(rep.repetitions()));
  for (int side : kCameraSides) {
    const auto wname = [side](const std::string& n) { return write_name(side, n); };
    const auto rname = [side](const std::string& n) { return read_name(side, n); };
    bool any = rep.figure(wname("fwrite")) || rep.figure(rname("read_crc32"));
    for (Compression c : kCompressions) {
      const std::string n(bcnav::mcap::name_of(c));
      any = any || rep.figure(wname(n)) || rep.figure(rname(n));
    }
    if (!any) {
      continue;
    }
    const Workload& w = workload(side);  // built already: its benchmarks ran
    std::printf(
        "\ncamera %s: %.0f s, %llu scans (%llu B) + %llu poses (%llu B) + %llu frames (%llu B) = "
        "%.2f MB\n",
        side_name(side).c_str(), kRecordingS, static_cast<unsigned long long>(w.count[0]),
        static_cast<unsigned long long>(w.size[0]), static_cast<unsigned long long>(w.count[1]),
        static_cast<unsigned long long>(w.size[1]), static_cast<unsigned long long>(w.count[2]),
        static_cast<unsigned long long>(w.size[2]), static_cast<double>(w.bytes) / 1e6);
    print_block(rep, "write", "fwrite", "fwrite", wname);
    print_block(rep, "read", "read_crc32", "read+crc32", rname);
  }
  std::printf(
      "\nfwrite: the message bytes through a 1 MiB stdio buffer, then fclose. read+crc32: the "
      "same file in 1 MiB freads, zlib crc32 over them. No fsync on either side; reads come "
      "from the page cache. Allocator: --malloc=%s.\n",
      malloc_policy.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  // Defaults for a shared, noisy machine: repetitions interleaved at random with the other
  // benchmarks' (so a busy spell hits the MCAP runs and their baselines alike) and medians.
  // Flags given on the command line come later and win.
  std::vector<char*> args{argv[0]};
  char repetitions[] = "--benchmark_repetitions=5";
  char interleave[] = "--benchmark_enable_random_interleaving=true";
  char aggregates[] = "--benchmark_display_aggregates_only=true";
  char min_time[] = "--benchmark_min_time=0.3";
  for (char* a : {repetitions, interleave, aggregates, min_time}) {
    args.push_back(a);
  }
  std::string malloc_policy = "glibc";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.starts_with("--malloc=")) {
      malloc_policy = a.substr(9);
    } else if (a == "--help") {
      std::printf(
          "bcnav-bench-mcap [--malloc=glibc|keep] [Google Benchmark flags]\n"
          "  --malloc=glibc  glibc's adaptive defaults, what bcnav-record gets (default)\n"
          "  --malloc=keep   fixed thresholds: freed memory stays in the process, so even a\n"
          "                  new writer's or reader's first chunk reuses memory already\n"
          "                  faulted in\n"
          "Defaults: %s %s %s %s\n",
          repetitions, interleave, aggregates, min_time);
      args.push_back(argv[i]);
    } else {
      args.push_back(argv[i]);
    }
  }
  if (malloc_policy == "keep") {
    // glibc gives freed blocks above its adaptive thresholds back to the kernel, and the next
    // allocation faults fresh pages in. The library keeps its buffers and contexts from chunk
    // to chunk, so that happens at most once per writer or reader (each benchmark iteration
    // makes one): with fixed thresholds not even then. The library used to allocate them
    // afresh for every chunk, and glibc's defaults cost it up to 10x (write none, 256x256).
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_TRIM_THRESHOLD, 512 << 20);
  } else if (malloc_policy != "glibc") {
    std::fprintf(stderr, "bcnav-bench-mcap: --malloc must be keep or glibc\n");
    return 1;
  }
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) {
    return 1;
  }
  register_benchmarks();
  SummaryReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  print_summary(reporter, malloc_policy);
  benchmark::Shutdown();
  scratch().clear();
  for (const std::string& f : reporter.failures()) {
    std::fprintf(stderr, "FAILED %s\n", f.c_str());
  }
  return reporter.failures().empty() ? 0 : 1;
}
