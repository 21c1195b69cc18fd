// What the controller writes: the drive command every tick, and telemetry (activations per
// camera frame, status at 1 Hz). A write never blocks and never allocates on the caller's
// thread; a board that needs a middleware thread to send hands the data over to it.
#pragma once

#include "hal/types.hpp"

namespace bcnav::hal {

class Drive {
 public:
  virtual ~Drive() = default;
  virtual void write(const DriveCommand& command) = 0;
};

class Telemetry {
 public:
  virtual ~Telemetry() = default;
  virtual void publish(const ActivationsData& activations) = 0;
  virtual void publish(const StatusData& status) = 0;
};

}  // namespace bcnav::hal
