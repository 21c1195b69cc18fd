// The hand-over between one producer thread and one consumer thread: a triple buffer. The
// producer fills back(), publish() makes it the newest; the consumer's acquire() takes the
// newest if there is a newer one than it holds. Neither side ever waits for the other or
// allocates, and a slow consumer simply skips samples (it wants the newest, not all).
//
// Used for every sensor sample (the middleware or simulation thread -> the control thread),
// for the controller's outputs (control thread -> the thread that sends them) and for the
// learner's weights (learner thread -> the inference network, as indices into three networks).
#pragma once

#include <array>
#include <atomic>
#include <cstdint>

namespace bcnav::hal {

template <class T>
class Latest {
 public:
  Latest() = default;
  Latest(const Latest&) = delete;
  Latest& operator=(const Latest&) = delete;

  // Producer: the slot to fill; publish() hands it over and gives the producer another one.
  // Returns true when it replaced a slot the consumer had not taken (that sample is skipped).
  T& back() { return slots_[back_]; }
  bool publish() {
    const std::uint8_t old =
        middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = static_cast<std::uint8_t>(old & kIndex);
    published_.fetch_add(1, std::memory_order_release);
    return (old & kFresh) != 0;
  }
  bool put(const T& value) {
    back() = value;
    return publish();
  }

  // Consumer: true when a newer slot than front() was taken.
  bool acquire() {
    if ((middle_.load(std::memory_order_acquire) & kFresh) == 0) return false;
    const std::uint8_t old = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = static_cast<std::uint8_t>(old & kIndex);
    return true;
  }
  const T& front() const { return slots_[front_]; }
  T& front() { return slots_[front_]; }
  // Copies the newest into out when there is a newer one; false (out untouched) otherwise.
  bool take(T& out) {
    if (!acquire()) return false;
    out = front();
    return true;
  }

  // Either side: how many times publish() ran.
  std::uint64_t published() const { return published_.load(std::memory_order_acquire); }

  // For networks and other objects made in place: all three slots, e.g. to initialise them.
  std::array<T, 3>& slots() { return slots_; }

 private:
  static constexpr std::uint8_t kIndex = 0x3;
  static constexpr std::uint8_t kFresh = 0x4;
  std::array<T, 3> slots_{};  // value-initialised: every page is touched at construction
  std::uint8_t back_ = 0;     // producer's
  std::uint8_t front_ = 1;    // consumer's
  std::atomic<std::uint8_t> middle_{2};
  std::atomic<std::uint64_t> published_{0};
};

}  // namespace bcnav::hal
