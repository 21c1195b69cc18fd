// One closed-loop run of a navigation policy against the simulation in the same process (no
// DDS): the code behind bcnav-nav-eval and the nav closed-loop unit test. The CNN policies are
// fed ORACLE activations, the boundary cells computed from the laser, i.e. what a perfect CNN
// would predict, so that the policies can be compared before a network is trained.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "firmware_like/cells/cell_kind.hpp"
#include "firmware_like/nav/clearance_policy.hpp"
#include "firmware_like/nav/cnn_paper_policy.hpp"
#include "firmware_like/nav/laser_policy.hpp"

namespace bcnav::tools::nav_eval {

enum class PolicyKind : std::uint8_t { kLaser, kCnnPaper, kClearance };

const char* to_string(PolicyKind kind);  // "laser", "cnn-paper", "clearance"
std::optional<PolicyKind> parse_policy_kind(std::string_view name);

struct RunConfig {
  std::string world;  // built-in name or file
  int spawn = 0;
  double seconds = 60.0;
  std::uint32_t sim_seed = 1;     // sensor noise
  std::uint64_t policy_seed = 1;  // turn directions
  int laser_rays = 24;
  double laser_noise_m = 0.0;
  PolicyKind policy = PolicyKind::kLaser;
  fw::cells::CellKind cells = fw::cells::CellKind::kB8;  // oracle cells of the CNN policies
  fw::cells::RangeSampling sampling = fw::cells::RangeSampling::kRay;
  fw::nav::LaserPolicyConfig laser;  // seed is overridden by policy_seed
  fw::nav::CnnPaperPolicyConfig cnn_paper;
  fw::nav::ClearancePolicyConfig clearance;
};

struct RunResult {
  std::uint32_t contacts = 0;  // wall contacts begun
  double distance_m = 0.0;     // path length of the robot centre
  double turning_fraction = 0.0;
  double blocked_fraction = 0.0;
  std::uint64_t ticks = 0;
  double contacts_per_100m() const {
    return distance_m > 0.0 ? 100.0 * contacts / distance_m : 0.0;
  }
};

// Throws what the simulation throws for a bad world or spawn.
RunResult run_closed_loop(const RunConfig& config);

}  // namespace bcnav::tools::nav_eval
