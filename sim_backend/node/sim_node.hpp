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
#include <span>
#include <string>
#include <vector>

#include "sim_backend/node/command_tracker.hpp"
#include "sim_backend/node/fault_injection.hpp"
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
  std::string secure_dir{};        // DDS-Security folder (the "sim" identity); empty: security off
  FaultConfig fault;               // dropped and delayed scan and camera samples (delays:
                                   // realtime only; lockstep has no wall time to be late in)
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
  FaultStats faults;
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
  // The tick's scan or camera sample through the fault injection, by its fate (drawn in
  // sense(), so a lockstep resend shares the original's): written, dropped (its seq consumed)
  // or held back in its ring. True when it was written now.
  bool offer_scan(std::int64_t stamp_ns, FaultAction fate);
  bool offer_camera(std::int64_t stamp_ns, FaultAction fate);
  bool write_scan(std::int64_t stamp_ns, std::span<const float> ranges);
  bool write_camera(std::int64_t stamp_ns, std::span<const std::uint8_t> rgb);
  // Writes the held-back samples whose time has come.
  void flush_delayed(std::int64_t now_ns);
  // Realtime: sleeps until `deadline_ns`, waking for each held-back sample's release on the way.
  void sleep_flushing(std::int64_t deadline_ns);
  void on_command(const DriveInput& cmd);  // DDS listener thread
  // Now and the drive writers matched, for the tracker's ownership rule (listener thread).
  Arrival arrival() const;
  // Says once that a second controller's commands are refused (mutex_ held).
  void report_foreign();
  void print_status(bool force);
  bool done() const;

  Simulation& sim_;
  NodeConfig config_;
  std::uint32_t session_;
  std::unique_ptr<wire::SimEndpoints> dds_;  // DDS types stay out of this header
  std::atomic<bool> dds_ready_{false};       // dds_ is set: the listener may read its counts
  NodeStats stats_;

  // The current tick's sensor readings, sized once at construction.
  struct Snapshot {
    std::int64_t stamp_ns = 0;
    std::vector<float> ranges;
    bool has_frame = false;
    std::vector<std::uint8_t> rgb;
    RobotState state;
    FaultAction scan_fate = FaultAction::kPass;  // drawn once per tick: resends keep it
    FaultAction camera_fate = FaultAction::kPass;
  } snapshot_;
  FaultDecider scan_faults_;
  FaultDecider camera_faults_;
  DelayRing<float> delayed_scans_;
  DelayRing<std::uint8_t> delayed_frames_;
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
