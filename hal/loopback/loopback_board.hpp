// The loopback board: the simulated robot (sim::Simulation) in the controller's own process,
// for tests and benchmarks. It is a lockstep board like bcnav-sim over DDS, with the wire
// replaced by the same Latest<> hand-overs: a simulation thread senses, publishes the samples,
// releases the clock to the tick, waits for the drive command that answers it, applies it and
// advances. The simulation (Simbody allocates as it integrates) never runs on the control
// thread, so the control thread's side is exactly that of the DDS board.
//
// Faults can be injected (a frozen sensor, a NaN range, a wrong frame size) to test the
// controller's failsafe without a network.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "hal/board.hpp"

namespace bcnav::sim {
struct SimConfig;
}

namespace bcnav::hal::loopback {

// Faults the simulation thread applies to what it publishes, for the simulation ticks in
// [from_tick, until_tick). A window in the future makes an injection exact: the simulation
// thread may already have sensed the tick after the last one answered.
struct InjectedFaults {
  std::atomic<bool> freeze_scan{false};     // stop publishing scans
  std::atomic<bool> freeze_camera{false};   // stop publishing frames
  std::atomic<bool> nan_range{false};       // ray 0 reads NaN
  std::atomic<bool> negative_range{false};  // ray 0 reads -1
  std::atomic<bool> small_frame{false};     // frames claim half the width and height
  std::atomic<std::uint64_t> from_tick{0};
  std::atomic<std::uint64_t> until_tick{~std::uint64_t{0}};
};

// How long, by default, the control thread waits for a tick, and the simulation for an
// answer, before reporting a time-out.
inline constexpr std::chrono::milliseconds kDefaultPatience{2000};

// What bcnav-controller sets (--world, --spawn, --sim-seed, --lockstep-patience, and the
// camera's image size, which its network decides), without the simulation's headers.
struct LoopbackBoardOptions {
  std::string world;       // built-in name or file; empty: the default world
  int spawn = 0;           // index into the world's spawn poses
  std::uint32_t seed = 1;  // the simulation's (sensor noise)
  int camera_width = 0;    // pixels; 0: the simulation's default
  int camera_height = 0;
  std::chrono::milliseconds patience = kDefaultPatience;
};

struct LoopbackStats {
  std::uint64_t ticks = 0;     // periods advanced
  std::uint32_t contacts = 0;  // contacts begun
  double distance_m = 0.0;     // path length travelled
};

class LoopbackBoard {
 public:
  explicit LoopbackBoard(const LoopbackBoardOptions& options);
  // The whole simulation's configuration, for tests and benchmarks that set more than the
  // options do. patience: as LoopbackBoardOptions::patience.
  explicit LoopbackBoard(const sim::SimConfig& config,
                         std::chrono::milliseconds patience = kDefaultPatience);
  ~LoopbackBoard();
  LoopbackBoard(const LoopbackBoard&) = delete;
  LoopbackBoard& operator=(const LoopbackBoard&) = delete;

  Board board();
  // Ends the simulation thread and wakes a control thread waiting on the clock.
  void stop();

  InjectedFaults& faults();
  LoopbackStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bcnav::hal::loopback
