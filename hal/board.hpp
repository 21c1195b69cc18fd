// A board: one complete set of drivers (ArduPilot's HAL idea). The controller core takes a
// Board and nothing else; dds/, loopback/ and replay/ each build one.
#pragma once

#include "hal/actuators.hpp"
#include "hal/clock.hpp"
#include "hal/link.hpp"
#include "hal/sensors.hpp"

namespace bcnav::hal {

struct Board {
  Clock& clock;
  Scanner& scanner;
  Camera& camera;
  PoseSensor& pose;
  ContactSensor& contact;
  Drive& drive;
  Telemetry& telemetry;
  Link& link;
};

}  // namespace bcnav::hal
