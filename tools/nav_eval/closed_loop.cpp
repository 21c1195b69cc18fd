#include "tools/nav_eval/closed_loop.hpp"

#include <array>
#include <cmath>
#include <span>
#include <vector>

#include "firmware_like/cells/boundary.hpp"
#include "firmware_like/cells/scan_view.hpp"
#include "sim_backend/simulation/simulation.hpp"

namespace bcnav::tools::nav_eval {

const char* to_string(PolicyKind kind) {
  switch (kind) {
    case PolicyKind::kLaser:
      return "laser";
    case PolicyKind::kCnnPaper:
      return "cnn-paper";
    case PolicyKind::kClearance:
      return "clearance";
  }
  return "?";
}

std::optional<PolicyKind> parse_policy_kind(std::string_view name) {
  for (PolicyKind k : {PolicyKind::kLaser, PolicyKind::kCnnPaper, PolicyKind::kClearance}) {
    if (name == to_string(k)) {
      return k;
    }
  }
  return std::nullopt;
}

RunResult run_closed_loop(const RunConfig& config) {
  sim::SimConfig sc;
  sc.world = config.world;
  sc.spawn = config.spawn;
  sc.seed = config.sim_seed;
  sc.laser.rays = config.laser_rays;
  sc.laser.noise_std_m = config.laser_noise_m;
  sim::Simulation sim(sc);

  fw::nav::LaserPolicyConfig lc = config.laser;
  lc.seed = config.policy_seed;
  fw::nav::CnnPaperPolicyConfig pc = config.cnn_paper;
  pc.seed = config.policy_seed;
  fw::nav::ClearancePolicyConfig cc = config.clearance;
  cc.seed = config.policy_seed;
  fw::nav::LaserPolicy laser(lc);
  fw::nav::CnnPaperPolicy paper(pc);
  fw::nav::ClearancePolicy clearance(cc);

  const double dt = 1.0 / sc.rate_hz;
  const auto ticks = static_cast<std::uint64_t>(std::llround(config.seconds * sc.rate_hz));
  std::vector<float> ranges(static_cast<std::size_t>(config.laser_rays));
  std::array<float, fw::cells::kMaxCellCount> act{};
  const int d = fw::cells::cell_count(config.cells);
  const std::span<float> cells_out(act.data(), static_cast<std::size_t>(d));

  RunResult result;
  sim::Pose2 last = sim.state().pose;
  std::uint64_t turning = 0;
  std::uint64_t blocked = 0;
  for (std::uint64_t i = 0; i < ticks; ++i) {
    sim.scan(ranges);
    const fw::cells::ScanView view{ranges, 0.0f, static_cast<float>(sim.laser().angle_increment()),
                                   static_cast<float>(sc.laser.range_max_m)};
    fw::nav::Twist cmd;
    bool is_turning = false;
    bool is_blocked = false;
    if (config.policy == PolicyKind::kLaser) {
      cmd = laser.step(view, dt);
      is_turning = laser.turning();
      is_blocked = laser.blocked();
    } else {
      fw::cells::boundary_cells(view, d, static_cast<float>(config.clearance.k), config.sampling,
                                cells_out);
      if (config.policy == PolicyKind::kCnnPaper) {
        cmd = paper.step(cells_out, dt);
        is_turning = paper.turning();
        is_blocked = paper.blocked();
      } else {
        cmd = clearance.step(cells_out, dt);
        is_turning = clearance.turning();
        is_blocked = clearance.blocked();
      }
    }
    turning += is_turning ? 1 : 0;
    blocked += is_blocked ? 1 : 0;
    sim.command(cmd.linear_mps, cmd.angular_rps);
    sim.advance();
    const sim::Pose2 now = sim.state().pose;
    result.distance_m += std::hypot(now.x - last.x, now.y - last.y);
    last = now;
  }
  result.ticks = ticks;
  result.contacts = sim.contacts_total();
  if (ticks > 0) {
    result.turning_fraction = static_cast<double>(turning) / static_cast<double>(ticks);
    result.blocked_fraction = static_cast<double>(blocked) / static_cast<double>(ticks);
  }
  return result;
}

}  // namespace bcnav::tools::nav_eval
