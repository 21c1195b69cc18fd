// The safety layer for the runs where the CNN drives while it is still learning (the paper's
// third cycle, where a human stepped in when the robot hit a wall). It watches the laser and
// the bumper and, when the robot is about to touch or touches a wall, takes the drive over:
//   1. back off: reverse at backoff_mps for backoff_s (cut short when something is behind),
//   2. turn in place toward the more open side until the front is clear (or a full turn),
//   3. hand back. Each take-over counts one intervention; contacts during it do not add more.
// Triggers: a range within +-touch_half_angle of straight ahead below radius + margin, a new
// contact (ContactData.contacts_total grows) or an ongoing one (touching).
#pragma once

#include <cstdint>
#include <numbers>
#include <optional>

#include "firmware_like/cells/scan_view.hpp"
#include "firmware_like/nav/twist.hpp"
#include "hal/types.hpp"

namespace bcnav::fw::nav {

struct SafetyConfig {
  double radius_m = 0.25;
  double margin_m = 0.08;
  double touch_half_angle_rad = std::numbers::pi / 2.0;  // the front half
  double backoff_mps = 0.2;
  double backoff_s = 1.0;
  double rear_margin_m = 0.05;  // stop backing when a rear ray is within radius + this
  double turn_rps = 0.4;
  double clear_range_m = 1.0;  // the front is clear when the +-clear_half_angle window is
  double clear_half_angle_rad = 30.0 * std::numbers::pi / 180.0;
};

class SafetyLayer {
 public:
  enum class Phase : std::uint8_t { kIdle, kBackingOff, kTurning };

  explicit SafetyLayer(const SafetyConfig& config = {});

  // One tick: the twist to apply instead of the policy's, or nullopt to let the policy drive.
  std::optional<Twist> step(const cells::ScanView& scan, const hal::ContactData& contact,
                            double dt_s);

  bool active() const { return phase_ != Phase::kIdle; }
  Phase phase() const { return phase_; }
  std::uint32_t interventions() const { return interventions_; }
  const SafetyConfig& config() const { return config_; }

 private:
  SafetyConfig config_;
  Phase phase_ = Phase::kIdle;
  std::uint32_t interventions_ = 0;
  std::uint32_t contacts_seen_ = 0;
  bool contacts_known_ = false;  // the first sample sets the baseline, it is not a new contact
  double phase_time_s_ = 0.0;
  double turned_rad_ = 0.0;
  int sign_ = 1;
};

}  // namespace bcnav::fw::nav
