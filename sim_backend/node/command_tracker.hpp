// Bookkeeping of the drive commands that reach the simulation: which one answers the current
// lockstep tick, and what went wrong with the others (duplicates, stale or future ticks, lost
// samples, a restarted peer). Pure logic, no DDS, so it is unit-tested on its own.
#pragma once

#include <cstdint>
#include <optional>

namespace bcnav::sim {

struct DriveInput {
  std::uint64_t seq = 0;           // header.seq of the command
  std::uint64_t answers_tick = 0;  // the tick it answers (lockstep)
  std::uint32_t session = 0;       // the controller's start-up id
  double linear_mps = 0.0;
  double angular_rps = 0.0;
  bool stop = false;
};

enum class CommandVerdict : std::uint8_t {
  kAccepted,   // answers the current tick (lockstep) / newest command (real time)
  kDuplicate,  // a sample seen before, or a second answer to the same tick
  kStale,      // answers a tick already done
  kFuture,     // answers a tick not yet published: the peer is confused about the clock
  kInvalid,    // answers the current tick but carries NaN or infinite velocities: the robot
               // is stopped for this period (the tick counts as answered, so lockstep goes on)
};

const char* to_string(CommandVerdict v);

struct CommandStats {
  std::uint64_t received = 0;
  std::uint64_t accepted = 0;
  std::uint64_t duplicates = 0;
  std::uint64_t stale = 0;
  std::uint64_t future = 0;
  std::uint64_t invalid = 0;      // non-finite velocities
  std::uint64_t lost = 0;         // gaps in header.seq within one session
  std::uint64_t peer_resets = 0;  // session changes after the first
};

class CommandTracker {
 public:
  // Lockstep: is `cmd` the answer to `current_tick`? `answered` says whether one was accepted.
  CommandVerdict on_lockstep(const DriveInput& cmd, std::uint64_t current_tick, bool answered);
  // Real time: every new sample is accepted; duplicates and gaps are still counted.
  CommandVerdict on_realtime(const DriveInput& cmd);

  const CommandStats& stats() const { return stats_; }
  // True once after a session change was seen; the node logs it.
  bool take_reset_event() {
    const bool r = reset_event_;
    reset_event_ = false;
    return r;
  }

 private:
  static bool finite(const DriveInput& cmd);
  // Tracks session and sequence; returns false for a repeated sample.
  bool track_sequence(const DriveInput& cmd);

  CommandStats stats_;
  std::optional<std::uint32_t> session_;
  std::optional<std::uint64_t> last_seq_;
  bool reset_event_ = false;
};

}  // namespace bcnav::sim
