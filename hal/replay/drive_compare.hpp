// The verdict of a replay: the controller's drive commands against the ones the recording
// holds, tick by tick. Pure logic over plain values (no DDS, no HAL board), shared by the
// replay board (bcnav-controller --hal replay) and bcnav-replay dds --lockstep.
//
// Each side is matched by the tick it answers; the first command per tick counts on each side.
// Doubles are compared bit for bit (a replay on the same build must be exact; -0.0 vs 0.0 or a
// different NaN is a divergence). The session field is random per start and not compared.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>

namespace bcnav::hal::replay {

struct DriveValues {
  double linear_mps = 0.0;
  double angular_rps = 0.0;
  std::uint8_t flags = 0;  // DRIVE_FLAG_* on the wire (1 = stop)
};

struct Divergence {
  std::uint64_t tick = 0;
  std::string field;  // "linear_mps", "angular_rps" or "flags"
  double recorded = 0.0;
  double replayed = 0.0;
};

struct ReplayReport {
  std::uint64_t ticks = 0;             // ticks replayed (released to the controller)
  std::uint64_t compared = 0;          // commands compared with a recorded one
  std::uint64_t divergences = 0;       // compared commands that differ in any field
  std::uint64_t without_recorded = 0;  // replayed ticks the recording has no command for
  std::uint64_t unanswered = 0;        // replayed ticks the controller did not answer
  std::uint64_t extra_answers = 0;     // second commands for a tick (either side)
  std::optional<Divergence> first;     // the earliest tick that differs

  bool diverged() const { return divergences > 0; }
  // "replay: 1200 ticks, 1200 commands compared, 0 divergences" or "replay: first divergence at
  // tick 57: angular_rps recorded 0.5 replayed 0.49999999999999994 (...)": 17 significant
  // digits, so the two values print differently whenever their bits differ.
  std::string line() const;
  // The same as a JSON object (for --stats files).
  std::string json() const;
};

class DriveComparator {
 public:
  void tick_replayed(std::uint64_t tick);
  void recorded(std::uint64_t tick, const DriveValues& v);
  void replayed(std::uint64_t tick, const DriveValues& v);
  // Counts what is left unmatched; call once, after the last tick.
  ReplayReport finish();
  const ReplayReport& report() const { return report_; }

 private:
  void compare(std::uint64_t tick, const DriveValues& recorded, const DriveValues& replayed);

  ReplayReport report_;
  std::map<std::uint64_t, DriveValues> recorded_;  // waiting for the replayed answer
  std::map<std::uint64_t, DriveValues> replayed_;  // waiting for the recorded one
  std::map<std::uint64_t, bool> ticks_;            // replayed ticks -> answered yet
  std::set<std::uint64_t> recorded_seen_;          // ticks with a recorded answer
  std::set<std::uint64_t> replayed_seen_;          // ticks the controller answered
};

}  // namespace bcnav::hal::replay
