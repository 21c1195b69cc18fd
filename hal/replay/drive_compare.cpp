#include "hal/replay/drive_compare.hpp"

#include <cstdio>
#include <cstring>

namespace bcnav::hal::replay {

namespace {

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

std::string g17(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

std::string ReplayReport::line() const {
  const std::string totals = std::to_string(ticks) + " ticks, " + std::to_string(compared) +
                             " commands compared, " + std::to_string(divergences) + " divergences";
  std::string extra;
  if (without_recorded > 0)
    extra += ", " + std::to_string(without_recorded) + " ticks with no recorded command";
  if (unanswered > 0) extra += ", " + std::to_string(unanswered) + " ticks unanswered";
  if (!first) return "replay: " + totals + extra;
  return "replay: first divergence at tick " + std::to_string(first->tick) + ": " + first->field +
         " recorded " + g17(first->recorded) + " replayed " + g17(first->replayed) + " (" + totals +
         extra + ")";
}

std::string ReplayReport::json() const {
  std::string s = "{\"ticks\": " + std::to_string(ticks) +
                  ", \"compared\": " + std::to_string(compared) +
                  ", \"divergences\": " + std::to_string(divergences) +
                  ", \"without_recorded\": " + std::to_string(without_recorded) +
                  ", \"unanswered\": " + std::to_string(unanswered) +
                  ", \"extra_answers\": " + std::to_string(extra_answers);
  if (first) {
    // Strings, so the 17 digits survive any JSON reader (and NaN stays representable).
    s += ", \"first_divergence\": {\"tick\": " + std::to_string(first->tick) + ", \"field\": \"" +
         first->field + "\", \"recorded\": \"" + g17(first->recorded) + "\", \"replayed\": \"" +
         g17(first->replayed) + "\"}";
  }
  return s + "}";
}

void DriveComparator::tick_replayed(std::uint64_t tick) {
  if (ticks_.emplace(tick, false).second) ++report_.ticks;
}

void DriveComparator::recorded(std::uint64_t tick, const DriveValues& v) {
  if (!recorded_seen_.insert(tick).second) {
    ++report_.extra_answers;  // the first answer counts, as the simulation accepted it
    return;
  }
  if (auto it = replayed_.find(tick); it != replayed_.end()) {
    compare(tick, v, it->second);
    replayed_.erase(it);
    return;
  }
  recorded_.emplace(tick, v);
}

void DriveComparator::replayed(std::uint64_t tick, const DriveValues& v) {
  if (!replayed_seen_.insert(tick).second) {
    ++report_.extra_answers;
    return;
  }
  if (auto t = ticks_.find(tick); t != ticks_.end()) t->second = true;
  if (auto it = recorded_.find(tick); it != recorded_.end()) {
    compare(tick, it->second, v);
    recorded_.erase(it);
    return;
  }
  replayed_.emplace(tick, v);
}

void DriveComparator::compare(std::uint64_t tick, const DriveValues& rec, const DriveValues& rep) {
  ++report_.compared;
  std::optional<Divergence> d;
  if (!same_bits(rec.linear_mps, rep.linear_mps)) {
    d = Divergence{tick, "linear_mps", rec.linear_mps, rep.linear_mps};
  } else if (!same_bits(rec.angular_rps, rep.angular_rps)) {
    d = Divergence{tick, "angular_rps", rec.angular_rps, rep.angular_rps};
  } else if (rec.flags != rep.flags) {
    d = Divergence{tick, "flags", static_cast<double>(rec.flags), static_cast<double>(rep.flags)};
  }
  if (!d) return;
  ++report_.divergences;
  if (!report_.first || tick < report_.first->tick) report_.first = d;
}

ReplayReport DriveComparator::finish() {
  report_.without_recorded += replayed_.size();
  replayed_.clear();
  for (const auto& [tick, answered] : ticks_) {
    if (!answered) ++report_.unanswered;
  }
  recorded_.clear();  // answers to ticks outside the replayed range (the recording's edges)
  return report_;
}

}  // namespace bcnav::hal::replay
