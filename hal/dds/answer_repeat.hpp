// The lockstep rule for answering a tick again (docs/topics.md, lockstep protocol), kept by
// every controller-side peer of the simulation: the controller's DDS board and the lockstep
// test peer (tools/drive_script).
//
// The simulation republishes a tick it has no answer for. Matching is two-sided, and an answer
// written before the controller's drive writer and the simulation's drive reader had both
// matched is lost for good (volatile): without a repeat both sides would wait for ever. But a
// SimTick of the answered tick that arrives after the answer does not by itself say the answer
// was lost: the first one can be the SimTick of the very resend whose samples completed the
// tick (the topics are separate writers, so it may arrive after them and after the answer).
// Resends are at least a resend period apart, so the second one since the answer was written
// does say it: the answer is written again then, and counting starts over. A repeat that
// crossed an answer still in flight reaches the simulation as a duplicate or a stale command,
// counted there and otherwise ignored.
//
// A newer tick means the simulation has the answer: nothing is due. A new simulation session
// (a restart) forgets the answer. Plain state, no allocation; not thread-safe: the caller
// serialises the calls.
#pragma once

#include <cstdint>
#include <optional>

namespace bcnav::hal::dds {

// SimTicks repeating the answered tick, since the answer was written, that make it due again.
inline constexpr int kRepeatsBeforeAnsweringAgain = 2;

class AnswerRepeat {
 public:
  // Every lockstep SimTick received, repeats included. Returns whether the answer last written
  // is due again (it stays due until take_due() or a newer tick).
  bool on_sim_tick(std::uint32_t session, std::uint64_t tick);
  // An answer to `tick` was written: the SimTicks repeating it are counted from here.
  void on_answer_written(std::uint64_t tick);
  // True once when the answer last written is due: the caller writes it again (which counts as
  // writing it: the repeats are counted from here).
  bool take_due();

 private:
  std::optional<std::uint32_t> session_;
  std::optional<std::uint64_t> newest_tick_;  // of session_
  std::optional<std::uint64_t> answered_;     // the tick the answer last written answers
  int repeats_since_written_ = 0;
  bool due_ = false;
};

}  // namespace bcnav::hal::dds
