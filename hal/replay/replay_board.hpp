// The replay board: a recorded lockstep run played back to the controller, tick by tick, and
// the controller's drive commands compared with the recorded ones (drive_compare.hpp).
//
// Threads: the board's reader thread streams the recording (MessageSource), rebuilds the ticks
// (TickAssembler), converts each tick's samples into the Latest<> slots and releases the tick
// to a LockstepClock; then it waits until the controller has answered that tick before it
// releases the next one - the simulation's side of the lockstep protocol. The control thread
// only sleeps on the clock, takes Latest<> slots and writes its command into a fixed-size
// hand-over: nothing on it allocates after start-up. Decoding happens on the reader thread, one
// tick ahead at most, so memory does not grow with the recording's length.
//
// At the end of the recording the clock reports Wake::kStopped and the controller finishes
// normally. This header names no DDS or MCAP type.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hal/board.hpp"
#include "hal/replay/drive_compare.hpp"
#include "hal/replay/message_source.hpp"

namespace bcnav::hal::replay {

struct ReplayBoardOptions {
  // How long one sleep_until waits for the reader thread before Wake::kTimedOut.
  std::chrono::milliseconds patience{1000};
};

struct ReplayBoardResult {
  ReplayReport report;
  bool finished = false;             // the whole recording was replayed
  std::optional<std::string> error;  // why the replay stopped early (names file, topic, where)
  std::vector<SourceDamage> damage;
  std::uint64_t messages = 0;
  std::uint64_t repeated_ticks = 0;
  std::uint64_t incomplete_ticks = 0;
  std::uint64_t backwards_ticks = 0;
  std::uint64_t recorded_commands = 0;
  std::uint64_t answer_overflows = 0;  // commands lost because the hand-over was full
};

class ReplayBoard {
 public:
  // Starts the reader thread at once; the first tick is released as soon as it is read.
  ReplayBoard(std::unique_ptr<MessageSource> source, const ReplayBoardOptions& options = {});
  ~ReplayBoard();
  ReplayBoard(const ReplayBoard&) = delete;
  ReplayBoard& operator=(const ReplayBoard&) = delete;

  hal::Board board();
  // Stops reading (a sleep in progress returns Wake::kStopped). Idempotent; the destructor
  // calls it. result() after stop() is final.
  void stop();
  // The outcome; stops the board first if it is still replaying. The same on every call.
  ReplayBoardResult result();
  const std::string& source_name() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bcnav::hal::replay
