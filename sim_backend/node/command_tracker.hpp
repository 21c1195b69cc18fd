// Bookkeeping of the drive commands that reach the simulation: which one answers the current
// lockstep tick, and what went wrong with the others (duplicates, stale or future ticks, lost
// samples, a restarted peer, a second controller). Pure logic, no DDS, so it is unit-tested on
// its own.
//
// One controller drives the robot at a time: its session (the id it picks at start-up) owns
// the drive. A command of another session is refused (kForeign) while the owner is alive: its
// writer still matched and its newest command younger than the takeover time. When the owner
// has gone quiet that long, or the newcomer's writer is the only one left, the newcomer takes
// over (a restarted controller, counted as a peer reset). So a second controller started by
// mistake on the same domain cannot fight the first for the wheels.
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
  kForeign,    // from another controller's session while the owner is alive: refused
};

// When and beside what a command arrived: the receiver's monotonic time and how many drive
// writers it has matched. The default (time 0, one writer) never refuses a newcomer.
struct Arrival {
  std::int64_t now_ns = 0;
  int writers = 1;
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
  std::uint64_t peer_resets = 0;  // session changes after the first (takeovers)
  std::uint64_t foreign = 0;      // commands of a second controller, refused
};

class CommandTracker {
 public:
  // takeover_ns: how long the owning session must have been silent before another one may
  // take the drive while both writers are matched (the node passes its command timeout).
  explicit CommandTracker(std::int64_t takeover_ns = 500'000'000) : takeover_ns_(takeover_ns) {}

  // Lockstep: is `cmd` the answer to `current_tick`? `answered` says whether one was accepted.
  CommandVerdict on_lockstep(const DriveInput& cmd, std::uint64_t current_tick, bool answered,
                             const Arrival& arrival = {});
  // Real time: every new sample of the owner is accepted; duplicates and gaps are counted.
  CommandVerdict on_realtime(const DriveInput& cmd, const Arrival& arrival = {});

  const CommandStats& stats() const { return stats_; }
  // True once after a session change was seen; the node logs it.
  bool take_reset_event() {
    const bool r = reset_event_;
    reset_event_ = false;
    return r;
  }
  // The session of a second controller once, when its first command was refused (0: none
  // new); the node logs it.
  std::uint32_t take_foreign_event() {
    const std::uint32_t s = foreign_event_;
    foreign_event_ = 0;
    return s;
  }
  std::optional<std::uint32_t> owner() const { return session_; }

 private:
  static bool finite(const DriveInput& cmd);
  // The ownership rule (above): false when `cmd` comes from a second controller.
  bool owns_drive(const DriveInput& cmd, const Arrival& arrival);
  // Tracks the owner's sequence; returns false for a repeated sample.
  bool track_sequence(const DriveInput& cmd);

  std::int64_t takeover_ns_;
  CommandStats stats_;
  std::optional<std::uint32_t> session_;  // the owner
  std::optional<std::uint64_t> last_seq_;
  std::int64_t owner_last_ns_ = 0;  // arrival of the owner's newest command
  std::optional<std::uint32_t> last_foreign_;
  std::uint32_t foreign_event_ = 0;
  bool reset_event_ = false;
};

}  // namespace bcnav::sim
