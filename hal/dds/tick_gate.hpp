// The lockstep gate: decides when a SimTick may be released to the controller's clock. A tick
// lists the topics that carry a sample with its stamp; the topics are separate writers, so
// their samples and the tick arrive in any order, and the gate is asked again on every arrival.
//
// Decisions (docs/topics.md, lockstep protocol):
//  - the same tick again (the simulation's resend while it waits for our answer) never moves
//    the clock back; it is counted. Its contacts are not resent, so a resend releases a
//    pending tick from waiting on contacts.
//  - a listed sample that can never come (that topic already delivered a newer stamp: each
//    topic arrives in order) does not hold the tick: it is released and counted incomplete,
//    because the controller must answer every tick or the simulation waits for ever. The
//    controller sees no new sample on that topic and judges the staleness itself.
//  - a newer tick while one is pending supersedes it (counted), the older is never released.
//  - a new simulation session (restart) starts over; samples stamped after the new tick are
//    the old session's and are forgotten.
// Not thread-safe: the board serialises the calls.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

namespace bcnav::hal::dds {

// Streams in the order of the SimTick.published bits (PUBLISHED_SCAN = 1 << kGateScan, ...).
enum GateStream : std::uint8_t { kGateScan = 0, kGatePose, kGateCamera, kGateContact };
inline constexpr std::size_t kGateStreams = 4;

struct TickInfo {
  std::int64_t stamp_ns = 0;
  std::uint64_t tick = 0;
  std::int64_t period_ns = 0;
  std::uint32_t session = 0;
  std::uint8_t published = 0;  // bit (1 << GateStream) per listed topic
};

struct TickRelease {
  std::int64_t stamp_ns = 0;
  std::uint64_t tick = 0;
  std::int64_t period_ns = 0;
};

struct TickGateCounters {
  std::uint64_t reached = 0;
  std::uint64_t repeated = 0;
  std::uint64_t incomplete = 0;
  std::uint64_t superseded = 0;
  std::uint64_t backwards = 0;
  std::uint64_t restarts = 0;
};

class TickGate {
 public:
  // A sample of `stream` stamped `stamp_ns` is now readable by the controller.
  std::optional<TickRelease> on_sample(GateStream stream, std::int64_t stamp_ns);
  std::optional<TickRelease> on_tick(const TickInfo& tick);
  const TickGateCounters& counters() const { return counters_; }
  // The newest tick released to the controller, if any. Whether a SimTick repeating it
  // calls for the answer again is answer_repeat.hpp's rule.
  std::optional<std::uint64_t> reached_tick() const { return reached_tick_; }

 private:
  std::optional<TickRelease> evaluate();

  std::array<std::optional<std::int64_t>, kGateStreams> newest_{};
  std::optional<TickInfo> pending_;
  bool pending_incomplete_ = false;  // a listed sample was given up on
  std::optional<std::uint64_t> reached_tick_;
  std::optional<std::uint32_t> session_;
  TickGateCounters counters_;
};

}  // namespace bcnav::hal::dds
