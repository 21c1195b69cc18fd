// A minimal lockstep peer of bcnav-sim: receives each tick's samples, checks them (order,
// stamps, sequence numbers) and answers with a drive command. Used by bcnav-drive-script, the
// integration tests and the lockstep benchmark; the real controller has its own HAL.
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
  // the tick says was published with its stamp. Returns false on time-out.
  bool next(TickSamples& out, std::chrono::milliseconds timeout);

  // Answers `tick` with a velocity command.
  void answer(std::uint64_t tick, double linear_mps, double angular_rps, bool stop = false);
  // Publishes a command with explicit fields (tests of the simulation's bookkeeping).
  void send(std::uint64_t answers_tick, double linear_mps, double angular_rps,
            std::uint32_t session, bool skip_seq = false);

  std::uint32_t session() const { return session_; }
  PeerStats stats() const;
  // True when the simulation's endpoints are matched (clock and drive).
  bool connected() const;

 private:
  struct Dds;
  void on_tick(const msg::SimTick& t);
  void check_seq(int stream, std::uint64_t seq);  // with mutex_ held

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
  PeerStats stats_;
  std::unique_ptr<Dds> dds_;  // last: its listeners use the members above
};

}  // namespace bcnav::tools
