// The whole controller's control thread allocates nothing after start-up: 1,000 ticks after a
// warm-up, with the loopback board and with the DDS board against bcnav-sim, float and int8
// inference, training on (inline, and on the learner thread). The simulation, the middleware,
// the learner and the event log run on threads of their own and may allocate; the control
// thread - read, labels, CNN, policy, write, training hand-off, telemetry - may not.
// Own binary, label alloc, no sanitizers (it replaces the allocator).
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "firmware_like/control/controller.hpp"
#include "hal/dds/dds_board.hpp"
#include "hal/loopback/loopback_board.hpp"
#include "sim_backend/simulation/simulation.hpp"
#include "tests/support/alloc_counter.hpp"
#include "tests/support/programs.hpp"
#include "tests/support/test_learners.hpp"

namespace bcnav::test {
namespace {

using namespace std::chrono_literals;
using namespace bcnav::fw;

constexpr int kWarmup = 100;
constexpr int kMeasured = 1000;
constexpr std::int64_t kPeriod = 50'000'000;

TEST(ControllerAlloc, TheHookSeesAnAllocationOnThisThread) {
  const std::size_t before = thread_heap_allocations();
  auto p = std::make_unique<std::vector<int>>(100);
  EXPECT_GE(thread_heap_allocations(), before + 2);
}

struct Variant {
  control::Mode mode;
  control::Inference inference;
  bool threaded_learner;
  control::CnnPolicy policy = control::CnnPolicy::kPaper;
  bool replay = false;  // the ConvNet (64 px) trained from a replay buffer with augmentation
};

std::unique_ptr<control::Learner> make_learner(const Variant& v) {
  return make_test_learner({.int8 = v.inference == control::Inference::kInt8,
                            .threaded = v.threaded_learner,
                            .replay = v.replay,
                            .replay_capacity = 40});  // fills in the warm-up: replacement runs
}

// Runs warm-up then the measured ticks on this thread; returns the allocations of the latter.
std::size_t measure(hal::Board board, const Variant& v, control::ControllerSummary& summary) {
  // Lockstep: the controller takes its period from the simulation's clock once it runs.
  while (board.clock.sleep_until(0) == hal::Wake::kTimedOut) {
  }
  auto learner = make_learner(v);
  control::EventLog log(temp_path("controller_alloc_events.csv"));
  control::ControllerConfig config;
  config.mode = v.mode;
  config.inference = v.inference;
  config.cnn_policy = v.policy;
  if (v.replay) {
    config.monitor.image_width = kReplayPixels;
    config.monitor.image_height = kReplayPixels;
  }
  control::Controller controller(board, *learner, log, config);
  std::atomic<bool> stop{false};
  controller.run(stop, kWarmup * kPeriod);
  const std::size_t before = thread_heap_allocations();
  controller.run(stop, kMeasured * kPeriod);
  const std::size_t allocations = thread_heap_allocations() - before;
  summary = controller.summary();
  learner->stop();
  return allocations;
}

void expect_real_work(const control::ControllerSummary& s, const Variant& v) {
  EXPECT_EQ(s.ticks, static_cast<std::uint64_t>(kWarmup + kMeasured));
  EXPECT_GE(s.forwards, static_cast<std::uint64_t>((kWarmup + kMeasured) / 2 - 2));
  if (v.mode != control::Mode::kTest) {
    EXPECT_GE(s.training_samples, 50u);  // 2 Hz over 55 s
  }
  EXPECT_EQ(s.failsafe_ticks, 0u);
}

std::string variant_name(const ::testing::TestParamInfo<Variant>& info) {
  std::string name = control::to_string(info.param.mode);
  name += std::string("_") + control::to_string(info.param.inference);
  name += info.param.threaded_learner ? "_threaded" : "_inline";
  name += std::string("_") + control::to_string(info.param.policy);
  if (info.param.replay) name += "_replay";
  for (char& c : name) {
    if (c == '-') c = '_';
  }
  return name;
}

class LoopbackAlloc : public ::testing::TestWithParam<Variant> {};

TEST_P(LoopbackAlloc, ControlThreadAllocatesNothing) {
  const Variant v = GetParam();
  sim::SimConfig sc;
  if (v.replay) {
    sc.camera.width = kReplayPixels;
    sc.camera.height = kReplayPixels;
  }
  hal::loopback::LoopbackBoard board(sc, 20s);
  control::ControllerSummary s;
  EXPECT_EQ(measure(board.board(), v, s), 0u);
  expect_real_work(s, v);
}

INSTANTIATE_TEST_SUITE_P(
    Variants, LoopbackAlloc,
    ::testing::Values(Variant{control::Mode::kTrainLaser, control::Inference::kFloat, false},
                      Variant{control::Mode::kTrainCnn, control::Inference::kInt8, false},
                      Variant{control::Mode::kTrainLaser, control::Inference::kFloat, true},
                      Variant{control::Mode::kTrainCnn, control::Inference::kInt8, true},
                      Variant{control::Mode::kTest, control::Inference::kFloat, false,
                              control::CnnPolicy::kClearance},
                      Variant{control::Mode::kTrainLaser, control::Inference::kFloat, false,
                              control::CnnPolicy::kClearance, true},
                      Variant{control::Mode::kTrainCnn, control::Inference::kInt8, false,
                              control::CnnPolicy::kClearance, true},
                      Variant{control::Mode::kTrainCnn, control::Inference::kFloat, true,
                              control::CnnPolicy::kClearance, true}),
    variant_name);

class DdsAlloc : public ::testing::TestWithParam<Variant> {};

TEST_P(DdsAlloc, ControlThreadAllocatesNothingAgainstBcnavSim) {
  const Variant v = GetParam();
  const int domain = test_domain();
  hal::dds::DdsBoard dds({.domain = domain, .lockstep_patience = 20s});
  // The simulation runs exactly the ticks the controller answers and then exits by itself: a
  // peer killed while it shares memory with this process is what Fast DDS copes with worst.
  const std::string sim_log = temp_path("controller_alloc_sim.log");
  tools::Child sim =
      start_program("bcnav-sim",
                    {"--domain", std::to_string(domain), "--clock", "lockstep", "--duration",
                     std::to_string((kWarmup + kMeasured) * 0.05), "--print-every", "0"},
                    sim_log);
  control::ControllerSummary s;
  EXPECT_EQ(measure(dds.board(), v, s), 0u);
  expect_real_work(s, v);
  EXPECT_EQ(sim.wait(60s), 0) << read_file(sim_log);
  dds.stop();
}

INSTANTIATE_TEST_SUITE_P(
    Variants, DdsAlloc,
    ::testing::Values(Variant{control::Mode::kTrainLaser, control::Inference::kFloat, false},
                      Variant{control::Mode::kTrainCnn, control::Inference::kInt8, false}),
    variant_name);

}  // namespace
}  // namespace bcnav::test
