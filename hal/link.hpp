// Whether the board still hears the robot: for DDS, whether the robot's writers are matched.
#pragma once

#include <cstdint>

namespace bcnav::hal {

enum class LinkState : std::uint8_t {
  kWaiting,    // no peer seen yet
  kConnected,  // peer present
  kLost,       // peer seen, then gone
};

class Link {
 public:
  virtual ~Link() = default;
  virtual LinkState state() = 0;
};

}  // namespace bcnav::hal
