// bcnav-sim's DDS node: publishes the simulated robot's scan, camera, pose, contacts and clock,
// and applies the drive commands it receives, in one of two clock modes:
//  - lockstep: after publishing tick N's samples and SimTick N, wait for the DriveCommand that
//    answers N, apply it, advance one period. Faster than real time and deterministic.
//  - realtime: follow CLOCK_MONOTONIC with absolute deadlines; apply the newest command; never
//    wait for anybody. Without a fresh command the robot is stopped (robot-side watchdog).
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "sim_backend/node/command_tracker.hpp"
#include "sim_backend/simulation/simulation.hpp"

namespace bcnav::wire {
struct SimEndpoints;  // the simulation's DDS endpoints (idl/wire/endpoints.hpp)
}

namespace bcnav::sim {

enum class ClockMode : std::uint8_t { kLockstep, kRealtime };
const char* to_string(ClockMode mode);

struct NodeConfig {
  int domain = 0;
  ClockMode clock = ClockMode::kLockstep;
  double duration_s = 0.0;         // simulated seconds to run; 0 = until stopped
  double print_every_s = 1.0;      // simulated seconds between status lines; 0 = quiet
  double resend_after_s = 1.0;     // lockstep: republish an unanswered tick after this long
  double command_timeout_s = 0.5;  // realtime: stop the robot without a fresher command
  double peer_wait_s = 2.0;        // lockstep: wait this long for readers before tick 0
  int min_readers = 1;             // lockstep: readers each sensor topic needs before tick 0
                                   // (2 = the controller and a recorder: nothing is missed)
};

struct NodeStats {
  std::uint64_t ticks = 0;
  std::uint64_t scans = 0;
  std::uint64_t frames = 0;
  std::uint64_t poses = 0;
  std::uint64_t contact_samples = 0;
  std::uint64_t contacts_total = 0;
  std::uint64_t clock_samples = 0;
  std::uint64_t resends = 0;          // lockstep: ticks republished while waiting
  std::uint64_t overruns = 0;         // realtime: periods whose deadline had already passed
  std::uint64_t skipped_periods = 0;  // realtime: periods skipped to catch up
  std::uint64_t failed_writes = 0;
  std::uint64_t command_timeouts = 0;  // realtime: times the watchdog stopped the robot
  CommandStats commands;
  double sim_s = 0.0;
  double wall_s = 0.0;
};

class SimNode {
 public:
  SimNode(Simulation& sim, const NodeConfig& config);
  ~SimNode();
  SimNode(const SimNode&) = delete;
  SimNode& operator=(const SimNode&) = delete;

  // Runs until duration_s of simulated time or until `stop` becomes true.
  NodeStats run(const std::atomic<bool>& stop);

 private:
  void run_lockstep(const std::atomic<bool>& stop);
  void run_realtime(const std::atomic<bool>& stop);
  // Reads the sensors once for the current tick into snapshot_.
  void sense(std::int64_t stamp_ns);
  // Publishes snapshot_ (scan, pose, camera when due, and, unless `repeat`, the contacts of the
  // last period), then SimTick. A repeat republishes the very same samples: sensing again
  // would draw new sensor noise and break lockstep determinism.
  void publish_tick(bool repeat);
  void on_command(const DriveInput& cmd);  // DDS listener thread
  void print_status(bool force);
  bool done() const;

  Simulation& sim_;
  NodeConfig config_;
  std::uint32_t session_;
  std::unique_ptr<wire::SimEndpoints> dds_;  // DDS types stay out of this header
  NodeStats stats_;

  // The current tick's sensor readings, sized once at construction.
  struct Snapshot {
    std::int64_t stamp_ns = 0;
    std::vector<float> ranges;
    bool has_frame = false;
    std::vector<std::uint8_t> rgb;
    RobotState state;
  } snapshot_;
  double next_print_s_ = 0.0;

  // Shared with the DDS listener thread.
  std::mutex mutex_;
  std::condition_variable answered_cv_;
  CommandTracker tracker_;
  std::uint64_t current_tick_ = 0;
  bool answered_ = false;
  DriveInput command_;                 // lockstep: the answer; realtime: the newest
  std::int64_t command_time_ns_ = -1;  // realtime: CLOCK_MONOTONIC receive time
};

}  // namespace bcnav::sim
