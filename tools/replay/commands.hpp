// The subcommands of bcnav-replay, each in its own file; main.cpp only parses the command line.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "hal/replay/replay_timeline.hpp"
#include "idl/wire/topics.hpp"

namespace bcnav::tools::replay {

// info FILE: what is in a recording. Exit 0 undamaged, 2 damaged but readable, 1 unreadable.
int run_info(const std::string& path);

struct TimedOptions {
  std::string path;
  int domain = 0;
  bcnav::hal::replay::ReplayClock clock =
      bcnav::hal::replay::ReplayClock::kLog;  // the recorded timing
  double rate = 1.0;                          // speed factor on the recorded time deltas
  bool loop = false;
  double start_s = 0.0;  // seconds into the recording, on `clock`
  double end_s = 0.0;    // 0 = to the end
  std::vector<wire::TopicId> topics;
  int min_readers = 0;          // wait until every topic has this many matched readers
  double reader_wait_s = 10.0;  // ... for at most this long, then start anyway (and say so)
  std::string secure_dir{};     // --secure: DDS-Security as the "sim" identity
};
// dds FILE: the recorded topics again, with their recorded timing (log time or stamps). Exit 0,
// or 1 on an error.
int run_timed(const TimedOptions& o, const std::atomic<bool>& stop);

struct LockstepOptions {
  std::string path;
  int domain = 0;
  double peer_wait_s = 10.0;       // for the controller's endpoints before tick 0
  double resend_after_s = 1.0;     // an unanswered tick is published again
  double answer_timeout_s = 30.0;  // then the replay gives up
  std::string secure_dir{};        // --secure: DDS-Security as the "sim" identity
};
// dds FILE --lockstep: the simulation's side of lockstep for an unchanged controller. Exit 0
// (no divergence), 3 (divergence), 1 (error: bad recording, the controller never answered).
int run_lockstep(const LockstepOptions& o, const std::atomic<bool>& stop);

}  // namespace bcnav::tools::replay
