// Sensor drivers: each read() copies the newest sample the board has into `out` and returns
// true, or returns false and leaves `out` untouched when nothing newer than the last read has
// arrived. A read never waits: the board fills its samples on its own (a middleware thread, a
// simulation thread, a recording), and the controller judges age and validity itself.
#pragma once

#include "hal/types.hpp"

namespace bcnav::hal {

class Scanner {
 public:
  virtual ~Scanner() = default;
  virtual bool read(ScanData& out) = 0;
};

class Camera {
 public:
  virtual ~Camera() = default;
  virtual bool read(ImageData& out) = 0;
};

class PoseSensor {
 public:
  virtual ~PoseSensor() = default;
  virtual bool read(PoseData& out) = 0;
};

class ContactSensor {
 public:
  virtual ~ContactSensor() = default;
  virtual bool read(ContactData& out) = 0;
};

}  // namespace bcnav::hal
