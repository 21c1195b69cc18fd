// The operator's view of a running controller: a status line every few seconds and the
// summary at exit. Runs on its own thread (stdio may allocate; the control thread must not):
// it sees the controller through a telemetry tee, the same StatusData the status topic gets.
#pragma once

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <thread>

#include "hal/actuators.hpp"
#include "hal/common/latest.hpp"

namespace bcnav::fw::app {

// Forwards everything to the board's telemetry and keeps the newest status for the console.
class TeeTelemetry final : public hal::Telemetry {
 public:
  explicit TeeTelemetry(hal::Telemetry& board) : board_(board) {}
  void publish(const hal::ActivationsData& a) override { board_.publish(a); }
  void publish(const hal::StatusData& s) override {
    board_.publish(s);
    status_.put(s);
  }
  bool take_status(hal::StatusData& out) { return status_.take(out); }

 private:
  hal::Telemetry& board_;
  hal::Latest<hal::StatusData> status_;
};

class Console {
 public:
  // Prints a line whenever at least every_s seconds of control time have passed since the
  // last one (0 = never). Also watches `signalled` and calls on_signal() once when it is set.
  // waits(): the controller's count of lockstep sleeps that timed out, to say when the
  // simulation has gone quiet.
  template <class OnSignal>
  Console(TeeTelemetry& tee, double every_s, const std::atomic<bool>& signalled, OnSignal on_signal,
          std::function<std::uint64_t()> waits)
      : tee_(tee),
        every_ns_(static_cast<std::int64_t>(every_s * 1e9)),
        signalled_(signalled),
        waits_(std::move(waits)) {
    thread_ = std::thread([this, on_signal] { run(on_signal); });
  }
  ~Console() { stop(); }
  void stop() {
    done_.store(true);
    if (thread_.joinable()) thread_.join();
  }

 private:
  template <class OnSignal>
  void run(OnSignal on_signal) {
    bool signal_handled = false;
    while (!done_.load()) {
      if (!signal_handled && signalled_.load()) {
        signal_handled = true;
        on_signal();
      }
      const std::uint64_t w = waits_();
      if (w >= reported_waits_ + 5) {
        reported_waits_ = w;
        std::printf(
            "[bcnav-controller] waiting: the simulation has not advanced for a while "
            "(%llu timed-out waits)\n",
            static_cast<unsigned long long>(w));
        std::fflush(stdout);
      }
      hal::StatusData s;
      if (tee_.take_status(s) && every_ns_ > 0 && s.stamp_ns >= next_ns_) {
        if (first_ns_ < 0) first_ns_ = s.stamp_ns;
        next_ns_ = s.stamp_ns + every_ns_;
        print(s, s.stamp_ns - first_ns_);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  static void print(const hal::StatusData& s, std::int64_t since_start_ns);

  TeeTelemetry& tee_;
  std::int64_t every_ns_;
  std::int64_t next_ns_ = 0;
  std::int64_t first_ns_ = -1;  // stamp of the first status: times are printed from there
  const std::atomic<bool>& signalled_;
  std::function<std::uint64_t()> waits_;
  std::uint64_t reported_waits_ = 0;
  std::atomic<bool> done_{false};
  std::thread thread_;
};

}  // namespace bcnav::fw::app
