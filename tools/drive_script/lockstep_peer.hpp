// A minimal lockstep peer of bcnav-sim: receives each tick's samples, checks them (order,
// stamps, sequence numbers) and answers with a drive command. Used by bcnav-drive-script, the
// integration tests and the lockstep benchmark; the real controller has its own HAL.
//
// Like the controller's DDS board, and by the same rule (hal/dds/answer_repeat.hpp), the peer
// writes its last command again when the simulation keeps republishing the tick that command
// answers: matching is two-sided, and a command written before the simulation's drive reader
// and our writer had matched each other is lost for good (volatile), which would leave both
// sides waiting for ever (docs/topics.md).
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "bcnav_msgs/CameraFrame.h"
#include "bcnav_msgs/Contact.h"
#include "bcnav_msgs/LaserScan.h"
#include "bcnav_msgs/Pose2D.h"
#include "bcnav_msgs/SimTick.h"
#include "hal/dds/answer_repeat.hpp"

namespace bcnav::wire {
struct ControllerEndpoints;  // the controller's DDS endpoints (idl/wire/endpoints.hpp)
}

namespace bcnav::tools {

struct TickSamples {
  msg::SimTick tick;
  msg::LaserScan scan;
  msg::Pose2D pose;
  bool has_camera = false;
  msg::CameraFrame camera;  // valid when has_camera
  std::vector<msg::Contact> contacts;
};

struct PeerStats {
  std::uint64_t ticks = 0;             // distinct ticks delivered by next()
  std::uint64_t repeated_ticks = 0;    // a tick seen again (the simulation republished it)
  std::uint64_t skipped_ticks = 0;     // tick numbers jumped over
  std::uint64_t backwards_ticks = 0;   // a tick older than the newest one
  std::uint64_t stamp_errors = 0;      // tick stamp != tick * period
  std::uint64_t seq_gaps = 0;          // missing header.seq values, over all topics
  std::uint64_t incomplete_ticks = 0;  // ticks given up: a listed sample never arrived
  std::uint64_t answers_repeated = 0;  // commands written again: their tick kept coming back
  std::uint64_t scans = 0, poses = 0, frames = 0, contacts = 0, clocks = 0;
};

class LockstepPeer {
 public:
  struct Options {
    int domain = 0;
    std::uint32_t session = 0;  // 0 = random
    bool want_camera = true;    // subscribe to the camera topic
  };
  explicit LockstepPeer(const Options& options);
  ~LockstepPeer();
  LockstepPeer(const LockstepPeer&) = delete;
  LockstepPeer& operator=(const LockstepPeer&) = delete;

  // Waits up to `timeout` for the next tick after the last one delivered, and for every sample
  // the tick says was published with its stamp. Returns false on time-out. While it waits it
  // writes the last command again when the answer-repeat rule says so (the simulation
  // republished the tick it answers twice since it was written; PeerStats::answers_repeated):
  // the peer is driven from one thread, and this is where that thread waits for the simulation.
  bool next(TickSamples& out, std::chrono::milliseconds timeout);

  // Answers `tick` with a velocity command.
  void answer(std::uint64_t tick, double linear_mps, double angular_rps, bool stop = false);
  // Publishes a command with explicit fields (tests of the simulation's bookkeeping). It is the
  // last command as much as an answer() is, and repeated the same way.
  void send(std::uint64_t answers_tick, double linear_mps, double angular_rps,
            std::uint32_t session, bool skip_seq = false);
  // Fault injection for tests: the next command is taken as written but never reaches the wire
  // (its seq is used up), as if written before the simulation's drive reader had matched.
  void inject_lost_command() { lose_next_command_ = true; }

  std::uint32_t session() const { return session_; }
  PeerStats stats() const;
  // True when the simulation's endpoints are matched (clock and drive).
  bool connected() const;

 private:
  struct Command {
    std::int64_t stamp_ns = 0;
    std::uint64_t answers_tick = 0;
    double linear_mps = 0.0;
    double angular_rps = 0.0;
    std::uint32_t session = 0;
    std::uint8_t flags = 0;
  };
  // The endpoints' handlers, on the middleware's listener threads.
  void on_tick(const msg::SimTick& t);
  void on_scan(const msg::LaserScan& s);
  void on_pose(const msg::Pose2D& p);
  void on_contact(const msg::Contact& c);
  void on_camera(const msg::CameraFrame& f);
  void check_seq(int stream, std::uint64_t seq);  // with mutex_ held
  // On the caller's thread, without mutex_: `c` becomes the last command, then is written.
  void send_command(const Command& c);
  void write(const Command& c);

  std::uint32_t session_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<msg::SimTick> ticks_;  // received, not yet delivered
  std::deque<msg::LaserScan> scans_;
  std::deque<msg::Pose2D> poses_;
  std::deque<std::unique_ptr<msg::CameraFrame>> frames_;
  std::deque<msg::Contact> contacts_;
  std::optional<std::uint64_t> newest_tick_;
  std::optional<std::uint64_t> delivered_tick_;
  std::int64_t delivered_stamp_ = 0;
  std::uint64_t last_seq_[5] = {};
  bool seen_[5] = {};
  std::optional<Command> last_command_;
  hal::dds::AnswerRepeat answer_repeat_;  // when next() writes last_command_ again
  bool lose_next_command_ = false;        // caller's thread only
  PeerStats stats_;
  std::unique_ptr<wire::ControllerEndpoints> dds_;  // last: its listeners use the members above
};

}  // namespace bcnav::tools
