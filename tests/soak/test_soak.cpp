// The soak: one hour of simulated time in lockstep (about ten minutes of wall time), with the
// whole controller in this process (the DDS board, the ConvNet trained on the learner thread
// from a replay buffer, int8 inference), bcnav-sim and bcnav-record as the peers. What an hour
// shows that the thousand-tick tests cannot: resident memory of every process flat once warm
// (a slow leak), zero heap allocations on the control thread all along, and a loop whose
// period does not drift (every tick answered on the simulation's grid, no overrun, no lost
// tick). Label soak, not run by tools/run-tests.sh; the command and the figures of a run are in
// docs/reliability.md. BCNAV_SOAK_SECONDS sets the simulated length (default 3600).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "firmware_like/control/controller.hpp"
#include "hal/dds/dds_board.hpp"
#include "tests/support/alloc_counter.hpp"
#include "tests/support/programs.hpp"
#include "tests/support/test_learners.hpp"

namespace bcnav::test {
namespace {

using namespace std::chrono_literals;
using namespace bcnav::fw;

constexpr std::int64_t kPeriodNs = 50'000'000;  // bcnav-sim's default 20 Hz
constexpr double kChunkS = 60.0;                // one sample of every figure per simulated minute
constexpr double kWarmupS = 300.0;              // the replay buffer (400 frames at 2 Hz) is full
// Resident memory may move by what the allocator keeps in its arenas; a leak of a few hundred
// bytes a tick would be 15 MiB an hour at 20 Hz.
constexpr double kMaxGrowthMiB = 8.0;

double soak_seconds() {
  const char* s = std::getenv("BCNAV_SOAK_SECONDS");
  const double v = s != nullptr ? std::atof(s) : 3600.0;
  return v >= 2 * kWarmupS ? v : 2 * kWarmupS;
}

// VmRSS of a process in MiB (-1 when it has gone).
double rss_mib(const std::string& pid) {
  std::ifstream in("/proc/" + pid + "/status");
  std::string key;
  while (in >> key) {
    if (key == "VmRSS:") {
      double kib = 0;
      in >> kib;
      return kib / 1024.0;
    }
    std::getline(in, key);
  }
  return -1.0;
}

struct Process {
  std::string name;
  std::string pid;
  std::vector<double> rss;  // one per chunk
};

TEST(Soak, AnHourInLockstepStaysFlat) {
  const double total_s = soak_seconds();
  const int chunks = static_cast<int>(total_s / kChunkS);
  const int warm_chunks = static_cast<int>(kWarmupS / kChunkS);
  const int domain = test_domain(31);
  const std::string d = std::to_string(domain);
  const std::string dir = temp_path("soak");
  std::filesystem::create_directories(dir);

  hal::dds::DdsBoardOptions options;
  options.domain = domain;
  options.lockstep_patience = 30s;
  hal::dds::DdsBoard dds(options);
  // The recorder first (camera frames left out: an hour of them is 2 GB), then the simulation,
  // which runs exactly the controller's ticks and exits by itself.
  tools::Child rec = start_program(
      "bcnav-record", {"-o", dir + "/soak.mcap", "--domain", d, "--exclude", "bcnav/camera"},
      dir + "/record.log");
  tools::Child sim =
      start_program("bcnav-sim",
                    {"--domain", d, "--clock", "lockstep", "--world", "test_maze", "--camera-width",
                     std::to_string(kReplayPixels), "--camera-height",
                     std::to_string(kReplayPixels), "--duration", std::to_string(chunks * kChunkS),
                     "--print-every", "0", "--stats", dir + "/sim.json"},
                    dir + "/sim.log");

  hal::Board board = dds.board();
  while (board.clock.sleep_until(0) == hal::Wake::kTimedOut) {
  }
  auto learner =
      make_test_learner({.int8 = true, .threaded = true, .replay = true, .replay_capacity = 400});
  control::EventLog log(dir + "/events.csv");
  control::ControllerConfig config;
  config.mode = control::Mode::kTrainCnn;
  config.inference = control::Inference::kInt8;
  config.cnn_policy = control::CnnPolicy::kClearance;
  config.monitor.image_width = kReplayPixels;
  config.monitor.image_height = kReplayPixels;
  control::Controller controller(board, *learner, log, config);

  std::vector<Process> procs = {{"controller (this process)", "self", {}},
                                {"bcnav-sim", std::to_string(sim.pid()), {}},
                                {"bcnav-record", std::to_string(rec.pid()), {}}};
  std::atomic<bool> stop{false};
  std::size_t allocations_after_warmup = 0;
  std::uint64_t overruns = 0, skipped = 0;
  double jitter_max_us = 0;
  std::int64_t ran_ns = 0;
  std::vector<double> wall_per_chunk;
  const auto t0 = std::chrono::steady_clock::now();
  for (int c = 0; c < chunks; ++c) {
    const std::size_t before = thread_heap_allocations();
    const auto w0 = std::chrono::steady_clock::now();
    const std::int64_t ran = controller.run(stop, static_cast<std::int64_t>(kChunkS * 1e9));
    const std::size_t allocations = thread_heap_allocations() - before;  // before any push_back
    wall_per_chunk.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count());
    ran_ns += ran;
    const control::StageStats& st = controller.loop_stats();
    overruns += st.overruns();
    skipped += st.skipped_cycles();
    jitter_max_us = std::max(jitter_max_us, st.jitter().us.max());
    if (c >= warm_chunks) allocations_after_warmup += allocations;
    for (Process& p : procs) p.rss.push_back(rss_mib(p.pid));
    ASSERT_EQ(ran, static_cast<std::int64_t>(kChunkS * 1e9))
        << "chunk " << c << ": the simulation stopped answering; log:\n"
        << read_file(dir + "/sim.log");
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  learner->stop();
  const control::ControllerSummary s = controller.summary();
  const auto sim_code = sim.wait(60s);
  rec.signal(SIGINT);
  const auto rec_code = rec.wait(60s);

  std::printf(
      "[soak] %.0f s simulated in %.0f s wall (simulated/wall %.1f); %llu ticks, %llu "
      "frames, %llu training samples, %u contacts\n",
      static_cast<double>(ran_ns) * 1e-9, wall_s, static_cast<double>(ran_ns) * 1e-9 / wall_s,
      static_cast<unsigned long long>(s.ticks), static_cast<unsigned long long>(s.frames),
      static_cast<unsigned long long>(s.training_samples), s.contacts);
  std::printf(
      "[soak] wall seconds per simulated minute: first %.1f, after warm-up %.1f, last %.1f\n",
      wall_per_chunk.front(), wall_per_chunk[static_cast<std::size_t>(warm_chunks)],
      wall_per_chunk.back());
  std::printf(
      "[soak] control thread: %zu heap allocations after warm-up; loop: %llu overruns, "
      "%llu skipped cycles, start jitter max %.3f us (on the simulation's clock)\n",
      allocations_after_warmup, static_cast<unsigned long long>(overruns),
      static_cast<unsigned long long>(skipped), jitter_max_us);
  for (const Process& p : procs) {
    const double warm = p.rss[static_cast<std::size_t>(warm_chunks - 1)];
    const double peak = *std::max_element(p.rss.begin() + warm_chunks, p.rss.end());
    std::printf(
        "[soak] %-26s RSS after warm-up %.1f MiB, peak after %.1f MiB, at the end %.1f "
        "MiB: growth %+.1f MiB\n",
        p.name.c_str(), warm, peak, p.rss.back(), peak - warm);
    EXPECT_GT(p.rss.back(), 0.0) << p.name << " had exited before the end";
    EXPECT_LE(peak - warm, kMaxGrowthMiB) << p.name << " resident memory grew after warm-up";
  }

  EXPECT_EQ(allocations_after_warmup, 0u) << "heap allocations on the control thread";
  // No drift: every period of the hour is one tick answered on the grid, none skipped.
  EXPECT_EQ(s.ticks, static_cast<std::uint64_t>(chunks * kChunkS * 1e9 / kPeriodNs));
  EXPECT_EQ(ran_ns, static_cast<std::int64_t>(chunks * kChunkS * 1e9));
  EXPECT_EQ(overruns, 0u);
  EXPECT_EQ(skipped, 0u);
  EXPECT_EQ(s.clock_restarts, 0u);
  EXPECT_GT(s.training_samples, static_cast<std::uint64_t>(chunks * kChunkS));  // ~2 Hz
  EXPECT_EQ(sim_code, 0) << read_file(dir + "/sim.log");
  EXPECT_EQ(rec_code, 0) << read_file(dir + "/record.log");
  dds.stop();
}

}  // namespace
}  // namespace bcnav::test
