// HAL drivers over Latest<> hand-overs: the part of a board that is the same whether the
// samples come from DDS, from a simulation in the same process or from a recording. A board
// owns the Latest<> buffers, fills the sensor ones from its own thread and drains the output
// ones (woken by the Notifier) on its own thread.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <mutex>

#include "hal/actuators.hpp"
#include "hal/common/latest.hpp"
#include "hal/sensors.hpp"

namespace bcnav::hal {

template <class Driver, class Data>
class LatestReader final : public Driver {
 public:
  explicit LatestReader(Latest<Data>& source) : source_(source) {}
  bool read(Data& out) override { return source_.take(out); }

 private:
  Latest<Data>& source_;
};

using LatestScanner = LatestReader<Scanner, ScanData>;
using LatestCamera = LatestReader<Camera, ImageData>;
using LatestPose = LatestReader<PoseSensor, PoseData>;
using LatestContact = LatestReader<ContactSensor, ContactData>;

// Wakes the thread that sends the outputs. notify() takes an uncontended mutex for a moment
// and makes one futex call: no allocation, no waiting on the sender's work.
class Notifier {
 public:
  void notify() {
    {
      std::lock_guard lock(mutex_);
      ++count_;
    }
    cv_.notify_one();
  }
  // Waits until notified after `seen` (or the timeout); returns the new count.
  template <class Duration>
  std::uint64_t wait(std::uint64_t seen, Duration timeout) {
    std::unique_lock lock(mutex_);
    cv_.wait_for(lock, timeout, [&] { return count_ != seen; });
    return count_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::uint64_t count_ = 0;
};

class LatestDrive final : public Drive {
 public:
  LatestDrive(Latest<DriveCommand>& sink, Notifier& wake) : sink_(sink), wake_(wake) {}
  void write(const DriveCommand& command) override {
    sink_.put(command);
    wake_.notify();
  }

 private:
  Latest<DriveCommand>& sink_;
  Notifier& wake_;
};

class LatestTelemetry final : public Telemetry {
 public:
  LatestTelemetry(Latest<ActivationsData>& activations, Latest<StatusData>& status, Notifier& wake)
      : activations_(activations), status_(status), wake_(wake) {}
  void publish(const ActivationsData& a) override {
    activations_.put(a);
    wake_.notify();
  }
  void publish(const StatusData& s) override {
    status_.put(s);
    wake_.notify();
  }

 private:
  Latest<ActivationsData>& activations_;
  Latest<StatusData>& status_;
  Notifier& wake_;
};

}  // namespace bcnav::hal
