// The boards bcnav-controller runs on (--hal dds | loopback | replay), each owned behind one
// interface, so that the composition root holds one board whichever it is: make_board builds
// the one the options name; main wires its drivers, waits until it is ready, stops it and asks
// it for its report.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "firmware_like/app/options.hpp"
#include "hal/board.hpp"

namespace bcnav::fw::app {

// What a board has to say once the run is over.
struct BoardReport {
  int exit_code = 0;        // 0, or the replay board's 2 (could not replay) or 3 (diverged)
  std::string stats_field;  // a field of the --stats JSON object, `"name": value` ("": none)
};

// One board and the threads behind it, alive as long as this object.
class OwnedBoard {
 public:
  virtual ~OwnedBoard() = default;

  // Its drivers, valid as long as it lives.
  virtual hal::Board board() = 0;
  // Before the controller starts: waits for what its first tick needs, saying what it waits
  // for. nullopt: go on; otherwise the exit code, the reason printed.
  virtual std::optional<int> wait_until_ready() { return std::nullopt; }
  // Wakes a control thread sleeping on its clock and stops its threads. From any thread, and
  // as often as asked.
  virtual void stop() = 0;
  // After stop(): prints what it found and says how the run ends.
  virtual BoardReport report() { return {}; }
};

// The board `o.board` names. The loopback board's camera renders what the network takes,
// `camera_width` x `camera_height` (over DDS the simulation's --camera-width/--camera-height
// must match, or the failsafe says so). Throws when the board cannot be made (a bad world, a
// domain the middleware refuses, a recording that cannot be read).
std::unique_ptr<OwnedBoard> make_board(const Options& o, int camera_width, int camera_height);

}  // namespace bcnav::fw::app
