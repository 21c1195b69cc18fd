#include "hal/dds/tick_gate.hpp"

namespace bcnav::hal::dds {

namespace {
constexpr std::uint8_t bit(std::size_t stream) {
  return static_cast<std::uint8_t>(1u << stream);
}
}  // namespace

std::optional<TickRelease> TickGate::on_sample(GateStream stream, std::int64_t stamp_ns) {
  auto& newest = newest_[stream];
  if (!newest || stamp_ns > *newest) newest = stamp_ns;
  return evaluate();
}

std::optional<TickRelease> TickGate::on_tick(const TickInfo& t) {
  if (session_ && *session_ != t.session) {
    ++counters_.restarts;
    reached_tick_.reset();
    if (pending_) ++counters_.superseded;
    pending_.reset();
    // The new session's samples cannot be newer than its tick; anything newer is the old one's.
    for (auto& n : newest_) {
      if (n && *n > t.stamp_ns) n.reset();
    }
  }
  session_ = t.session;

  if (reached_tick_ && t.tick <= *reached_tick_) {
    if (t.tick == *reached_tick_) {
      ++counters_.repeated;
    } else {
      ++counters_.backwards;
    }
    return std::nullopt;
  }
  if (pending_) {
    if (t.tick == pending_->tick) {
      ++counters_.repeated;
      // The simulation resends scan, pose and camera with a repeat, but not the contacts.
      const std::uint8_t contact = bit(kGateContact);
      if ((pending_->published & contact) != 0 && newest_[kGateContact] != pending_->stamp_ns) {
        pending_->published = static_cast<std::uint8_t>(pending_->published & ~contact);
        pending_incomplete_ = true;
      }
      return evaluate();
    }
    if (t.tick < pending_->tick) {
      ++counters_.backwards;
      return std::nullopt;
    }
    ++counters_.superseded;
  }
  pending_ = t;
  pending_incomplete_ = false;
  return evaluate();
}

std::optional<TickRelease> TickGate::evaluate() {
  if (!pending_) return std::nullopt;
  const std::int64_t stamp = pending_->stamp_ns;
  bool incomplete = pending_incomplete_;
  for (std::size_t s = 0; s < kGateStreams; ++s) {
    if ((pending_->published & bit(s)) == 0) continue;
    const auto& newest = newest_[s];
    if (newest && *newest == stamp) continue;
    if (newest && *newest > stamp) {
      incomplete = true;  // that topic has moved past this tick: its sample is lost
      continue;
    }
    return std::nullopt;  // still on its way
  }
  const TickRelease r{stamp, pending_->tick, pending_->period_ns};
  reached_tick_ = pending_->tick;
  pending_.reset();
  ++counters_.reached;
  if (incomplete) ++counters_.incomplete;
  return r;
}

}  // namespace bcnav::hal::dds
