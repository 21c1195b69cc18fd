// A lossy, late wire on purpose: bcnav-sim's fault injection (--fault-drop, --fault-delay-ms,
// --fault-delay-fraction) drops a fraction of the camera and scan samples before they are
// written and holds another fraction back for a while, so the controller's input monitor and
// failsafe can be exercised against the wire as it behaves on a bad day. One mechanism, used by
// the node for both streams; pure logic, no DDS, unit-tested alone.
//
//  - FaultDecider: per sample of one stream, pass, drop or delay. Its own generator, seeded from
//    the simulation's seed and the stream, so a lockstep run drops the same samples every time;
//    each sample draws twice, whatever the settings, so the drop pattern of a seed does not
//    change when only the delay settings do.
//  - DelayRing: the samples held back, in a fixed ring of slots sized at construction (no
//    allocation per sample), released in order once their time has come; the node's loop
//    flushes it between its deadlines, the physics never waits for it.
//
// The wire's seq stays honest: a dropped sample still consumes its header.seq (the receiver
// sees the gap and counts the sample lost, as it would on a real wire); a delayed sample keeps
// its sensing stamp and takes its seq when it is finally written (seq counts writes in order).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace bcnav::sim {

struct FaultConfig {
  double drop_fraction = 0.0;   // of the camera and scan samples, in [0, 1]
  double delay_ms = 0.0;        // how long a delayed sample is held, in [0, kMaxDelayMs]
  double delay_fraction = 0.0;  // of the samples not dropped, in [0, 1]
  std::uint32_t seed = 1;       // the simulation's seed

  static constexpr double kMaxDelayMs = 10'000.0;

  bool drops() const { return drop_fraction > 0.0; }
  bool delays() const { return delay_fraction > 0.0 && delay_ms > 0.0; }
  bool active() const { return drops() || delays(); }
};

// Why `config` cannot be used ("" when it can): a fraction outside [0, 1] or not a number, a
// delay out of range, a delay fraction without a delay.
std::string check(const FaultConfig& config);
// One line for the start-up message: "drop 10% of scan and camera samples, delay 5% by 300 ms
// (seed 1)", or "none".
std::string describe(const FaultConfig& config);

enum class FaultAction : std::uint8_t { kPass, kDrop, kDelay };

// The streams faults apply to; each has a generator of its own.
enum class FaultStream : std::uint8_t { kScan = 1, kCamera = 2 };

class FaultDecider {
 public:
  FaultDecider(const FaultConfig& config, FaultStream stream);
  // The fate of the stream's next sample.
  FaultAction next();

 private:
  double uniform();  // [0, 1), 53 bits

  double drop_;
  double delay_;
  std::uint64_t state_;
};

// Samples of one stream held back until their release time. A slot holds `payload_size`
// elements of T (the scan's ranges, the camera's bytes) and the sample's stamp.
template <class T>
class DelayRing {
 public:
  struct Slot {
    std::int64_t release_ns = 0;
    std::int64_t stamp_ns = 0;
    std::vector<T> payload;
  };

  DelayRing(std::size_t capacity, std::size_t payload_size) : slots_(capacity) {
    for (Slot& s : slots_) s.payload.resize(payload_size);
  }

  // How many slots a stream of `rate_hz` samples held `delay_ms` each needs: every sample
  // pending at once, plus one for the sample pushed in the period its predecessor leaves, plus
  // one of margin for a loop that runs late.
  static std::size_t capacity_for(double delay_ms, double rate_hz);

  std::size_t capacity() const { return slots_.size(); }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == slots_.size(); }

  // Copies a sample in (the first min(payload, slot) elements). False when full: release the
  // oldest first (pop()), then push.
  bool push(std::int64_t release_ns, std::int64_t stamp_ns, std::span<const T> payload) {
    if (full()) return false;
    Slot& s = slots_[(head_ + size_) % slots_.size()];
    s.release_ns = release_ns;
    s.stamp_ns = stamp_ns;
    const std::size_t n = payload.size() < s.payload.size() ? payload.size() : s.payload.size();
    for (std::size_t i = 0; i < n; ++i) s.payload[i] = payload[i];
    ++size_;
    return true;
  }
  // The oldest pending sample; only when !empty().
  const Slot& front() const { return slots_[head_]; }
  void pop() {
    if (size_ == 0) return;
    head_ = (head_ + 1) % slots_.size();
    --size_;
  }
  // True when the oldest pending sample is due at `now_ns`.
  bool due(std::int64_t now_ns) const { return size_ > 0 && front().release_ns <= now_ns; }
  // The release time of the oldest pending sample, if any.
  std::optional<std::int64_t> next_release_ns() const {
    if (size_ == 0) return std::nullopt;
    return front().release_ns;
  }

 private:
  std::vector<Slot> slots_;
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

template <class T>
std::size_t DelayRing<T>::capacity_for(double delay_ms, double rate_hz) {
  const double pending = delay_ms * 1e-3 * rate_hz;
  const double whole = pending > 0.0 ? pending : 0.0;
  return static_cast<std::size_t>(whole) + 3;
}

// What the faults did, per stream, for the statistics.
struct FaultStats {
  std::uint64_t scans_dropped = 0;
  std::uint64_t scans_delayed = 0;
  std::uint64_t frames_dropped = 0;
  std::uint64_t frames_delayed = 0;
  std::uint64_t released_early = 0;   // a full ring released its oldest sample before its time
  std::uint64_t pending_at_exit = 0;  // held back and never written
};

}  // namespace bcnav::sim
