// Conversions between the wire messages (bcnav_msgs) and the HAL's plain structs: library
// bcnav_hal_convert, shared by the boards that receive wire samples (dds/ live, replay/ from a
// recording); the only place that knows both. Every function writes into an existing object,
// so a receive path converts straight into a Latest<> slot without a temporary.
#pragma once

#include <array>
#include <cstdint>

#include "bcnav_msgs/ActivationsPubSubTypes.h"
#include "bcnav_msgs/CameraFramePubSubTypes.h"
#include "bcnav_msgs/ContactPubSubTypes.h"
#include "bcnav_msgs/ControllerStatusPubSubTypes.h"
#include "bcnav_msgs/DriveCommandPubSubTypes.h"
#include "bcnav_msgs/LaserScanPubSubTypes.h"
#include "bcnav_msgs/Pose2DPubSubTypes.h"
#include "hal/types.hpp"

namespace bcnav::hal::dds {

void to_hal(const msg::LaserScan& in, ScanData& out);
void to_hal(const msg::Pose2D& in, PoseData& out);
// Copies the image rows only (height * step_bytes, clamped to the buffer), not all 192 KiB.
void to_hal(const msg::CameraFrame& in, ImageData& out);

void to_wire(const DriveCommand& in, std::uint64_t answers_tick, std::uint32_t session,
             msg::DriveCommand& out);
void to_wire(const ActivationsData& in, msg::Activations& out);
// Allocates (the stage sequence): for the sender thread only.
void to_wire(const StatusData& in, msg::ControllerStatus& out);

// The bumper state from the stream of contact events: contacts_total as the simulation counts
// it, touching while any surface's contact is between BEGIN and END, the newest normal.
class ContactTracker {
 public:
  void add(const msg::Contact& c);
  const ContactData& data() const { return data_; }

 private:
  static constexpr std::size_t kMaxTouching = 16;  // surfaces touched at once; more are lumped
  ContactData data_;
  std::array<std::uint32_t, kMaxTouching> touching_{};
  std::size_t touching_count_ = 0;
  bool overflow_ = false;  // more surfaces than kMaxTouching: touching until the next END
};

}  // namespace bcnav::hal::dds
