#include "sim_backend/node/command_tracker.hpp"

#include <cmath>

namespace bcnav::sim {

const char* to_string(CommandVerdict v) {
  switch (v) {
    case CommandVerdict::kAccepted:
      return "accepted";
    case CommandVerdict::kDuplicate:
      return "duplicate";
    case CommandVerdict::kStale:
      return "stale";
    case CommandVerdict::kFuture:
      return "future";
    case CommandVerdict::kInvalid:
      return "invalid";
    case CommandVerdict::kForeign:
      return "foreign";
  }
  return "?";
}

bool CommandTracker::owns_drive(const DriveInput& cmd, const Arrival& arrival) {
  ++stats_.received;
  if (!session_ || *session_ == cmd.session) {
    owner_last_ns_ = arrival.now_ns;
    return true;
  }
  const bool owner_quiet = arrival.now_ns - owner_last_ns_ > takeover_ns_;
  if (arrival.writers <= 1 || owner_quiet) {
    owner_last_ns_ = arrival.now_ns;
    return true;  // track_sequence() counts the takeover
  }
  ++stats_.foreign;
  if (last_foreign_ != cmd.session) {
    last_foreign_ = cmd.session;
    foreign_event_ = cmd.session;
  }
  return false;
}

bool CommandTracker::track_sequence(const DriveInput& cmd) {
  if (!session_ || *session_ != cmd.session) {
    if (session_) {
      ++stats_.peer_resets;
      reset_event_ = true;
    }
    session_ = cmd.session;
    last_seq_ = cmd.seq;
    return true;
  }
  if (last_seq_ && cmd.seq <= *last_seq_) {
    ++stats_.duplicates;
    return false;
  }
  if (last_seq_ && cmd.seq > *last_seq_ + 1) stats_.lost += cmd.seq - *last_seq_ - 1;
  last_seq_ = cmd.seq;
  return true;
}

CommandVerdict CommandTracker::on_lockstep(const DriveInput& cmd, std::uint64_t current_tick,
                                           bool answered, const Arrival& arrival) {
  if (!owns_drive(cmd, arrival)) return CommandVerdict::kForeign;
  if (!track_sequence(cmd)) return CommandVerdict::kDuplicate;
  if (cmd.answers_tick < current_tick) {
    ++stats_.stale;
    return CommandVerdict::kStale;
  }
  if (cmd.answers_tick > current_tick) {
    ++stats_.future;
    return CommandVerdict::kFuture;
  }
  if (answered) {
    ++stats_.duplicates;
    return CommandVerdict::kDuplicate;
  }
  if (!finite(cmd)) {
    ++stats_.invalid;
    return CommandVerdict::kInvalid;
  }
  ++stats_.accepted;
  return CommandVerdict::kAccepted;
}

bool CommandTracker::finite(const DriveInput& cmd) {
  return std::isfinite(cmd.linear_mps) && std::isfinite(cmd.angular_rps);
}

CommandVerdict CommandTracker::on_realtime(const DriveInput& cmd, const Arrival& arrival) {
  if (!owns_drive(cmd, arrival)) return CommandVerdict::kForeign;
  if (!track_sequence(cmd)) return CommandVerdict::kDuplicate;
  if (!finite(cmd)) {
    ++stats_.invalid;
    return CommandVerdict::kInvalid;
  }
  ++stats_.accepted;
  return CommandVerdict::kAccepted;
}

}  // namespace bcnav::sim
