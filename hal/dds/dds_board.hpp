// The Fast DDS board: the controller's drivers over the bcnav topics (docs/topics.md).
//
// Sensor samples are converted on the middleware's listener threads straight into Latest<>
// slots, so the control thread reads without waiting on the network or allocating. Outputs go
// the other way: the control thread hands them over (Latest<> + Notifier) and a board-owned
// sender thread writes them to DDS. In lockstep the clock is the simulation's SimTick, released
// to the controller only once every sample the tick lists has arrived.
//
// This header names no DDS type (the implementation is behind a pointer): the controller app
// includes it, and nothing of the middleware leaks into the controller core.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "hal/board.hpp"

namespace bcnav::hal::dds {

struct DdsBoardOptions {
  int domain = 0;
  // Lockstep: the clock is the simulation's (SimTick); otherwise CLOCK_MONOTONIC.
  bool lockstep = true;
  // How long one lockstep sleep_until waits for the simulation before Wake::kTimedOut.
  std::chrono::milliseconds lockstep_patience{1000};
  // Real time: the link is lost once the simulation's clock (every period from bcnav-sim) has
  // been silent this long, even while its writers are still matched - a killed simulation
  // unmatches only when its participant lease runs out (20 s). Lockstep ignores it.
  std::chrono::milliseconds clock_silence{500};
  // DDS-Security folder (tools/make-secure-dir.sh): the participant authenticates as the
  // "controller" identity; empty: security off.
  std::string secure_dir{};
  std::string participant_name = "bcnav-controller";
  std::uint32_t session = 0;  // the DriveCommand session; 0 picks a random non-zero one
};

// Indices of DdsBoardStats' per-topic arrays.
enum class SensorTopic : std::uint8_t { kScan, kPose, kCamera, kContact, kClock };
inline constexpr std::size_t kSensorTopics = 5;
constexpr std::size_t index(SensorTopic t) {
  return static_cast<std::size_t>(t);
}

struct DdsBoardStats {
  std::array<std::uint64_t, kSensorTopics> received{};    // valid samples per topic
  std::array<std::uint64_t, kSensorTopics> seq_gaps{};    // samples missing by header.seq
  std::array<std::uint64_t, kSensorTopics> seq_resets{};  // seq went backwards (writer restart)
  // Listener threads seen per topic (saturates at 8), and listener calls that began while
  // another call for the same topic was still running (what the per-topic mutex guards).
  std::array<std::uint32_t, kSensorTopics> listener_threads{};
  std::array<std::uint64_t, kSensorTopics> listener_overlaps{};

  std::uint64_t ticks_reached = 0;     // lockstep: SimTicks released to the clock
  std::uint64_t ticks_repeated = 0;    // the same tick again (the simulation's resend)
  std::uint64_t ticks_incomplete = 0;  // released although a listed sample can never come
  std::uint64_t ticks_superseded = 0;  // a newer tick arrived before this one was complete
  std::uint64_t ticks_backwards = 0;   // older than the tick already reached (ignored)
  std::uint64_t ticks_ignored = 0;     // real-time SimTicks (board or simulation not lockstep)
  std::uint64_t sim_restarts = 0;      // the SimTick session changed
  std::uint32_t sim_session = 0;       // the newest SimTick session

  std::uint64_t drive_sent = 0;
  // Answers sent again: their tick came back twice after them (hal/dds/answer_repeat.hpp).
  std::uint64_t drive_resent = 0;
  std::uint64_t activations_sent = 0;
  std::uint64_t status_sent = 0;
  std::uint64_t failed_writes = 0;
};

class DdsBoard {
 public:
  // Creates the participant, the readers and writers, and starts the sender thread. Throws
  // std::runtime_error when the middleware refuses (for example a domain id out of range).
  explicit DdsBoard(const DdsBoardOptions& options);
  ~DdsBoard();
  DdsBoard(const DdsBoard&) = delete;
  DdsBoard& operator=(const DdsBoard&) = delete;

  // The drivers; valid as long as the DdsBoard lives.
  hal::Board board();
  // Wakes a sleep in progress (it returns Wake::kStopped) and stops the sender thread. Outputs
  // written after stop() are not sent. Idempotent; the destructor calls it.
  void stop();
  DdsBoardStats stats() const;
  std::uint32_t session() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bcnav::hal::dds
