// bcnav-nav-eval: runs navigation policies in closed loop against the in-process simulation and
// prints, per world, wall contacts, distance, contacts per 100 m and the time spent turning and
// blocked. The CNN policies drive on oracle boundary cells (see closed_loop.hpp).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "sim_backend/world/world_loader.hpp"
#include "tools/nav_eval/closed_loop.hpp"

namespace {

using bcnav::tools::nav_eval::PolicyKind;

struct Variant {
  PolicyKind policy;
  bcnav::fw::cells::CellKind cells;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Closed-loop evaluation of the navigation policies in the simulation"};
  std::vector<std::string> policies{"laser", "cnn-paper", "clearance"};
  std::vector<std::string> cell_names{"b8"};
  std::vector<std::string> worlds;
  std::vector<int> spawns{0};
  std::vector<std::uint64_t> seeds{1};
  double seconds = 180.0;
  int rays = 24;
  double noise = 0.0;
  std::string sampling_name = "ray";
  double front_half_angle_deg = -1.0;
  app.add_option("-p,--policy", policies, "laser, cnn-paper, clearance (several allowed)");
  app.add_option("-c,--cells", cell_names, "oracle cells of the CNN policies: b8, b12, b24");
  app.add_option("-w,--world", worlds, "worlds (built-in names or files); default: all built-in");
  app.add_option("--spawn", spawns, "spawn indices (several allowed)");
  app.add_option("--seed", seeds, "policy seeds (several allowed)");
  app.add_option("-s,--seconds", seconds, "simulated seconds per run")->check(CLI::PositiveNumber);
  app.add_option("--rays", rays, "laser rays over 360 degrees")->check(CLI::PositiveNumber);
  app.add_option("--noise", noise, "laser range noise, standard deviation in metres");
  app.add_option("--sampling", sampling_name, "oracle range sampling: ray, sector-min");
  app.add_option("--front-half-angle", front_half_angle_deg,
                 "laser policy front cone half angle, degrees (default: the policy's)");
  CLI11_PARSE(app, argc, argv);

  const auto sampling = bcnav::fw::cells::parse_range_sampling(sampling_name);
  if (!sampling) {
    std::fprintf(stderr, "bcnav-nav-eval: unknown --sampling '%s' (ray, sector-min)\n",
                 sampling_name.c_str());
    return 2;
  }
  std::vector<Variant> variants;
  for (const std::string& p : policies) {
    const auto kind = bcnav::tools::nav_eval::parse_policy_kind(p);
    if (!kind) {
      std::fprintf(stderr, "bcnav-nav-eval: unknown --policy '%s' (laser, cnn-paper, clearance)\n",
                   p.c_str());
      return 2;
    }
    if (*kind == PolicyKind::kLaser) {
      variants.push_back({*kind, bcnav::fw::cells::CellKind::kB8});
      continue;
    }
    for (const std::string& c : cell_names) {
      const auto cells = bcnav::fw::cells::parse_cell_kind(c);
      if (!cells || !bcnav::fw::cells::is_boundary(*cells)) {
        std::fprintf(stderr, "bcnav-nav-eval: --cells '%s' is not a boundary kind (b8, b12, b24)\n",
                     c.c_str());
        return 2;
      }
      variants.push_back({*kind, *cells});
    }
  }
  if (worlds.empty()) {
    worlds = bcnav::sim::builtin_world_names();
  }

  std::printf("%-18s %-18s %5s %5s %9s %10s %10s %8s %8s\n", "world", "policy", "spawn", "seed",
              "contacts", "distance_m", "per_100m", "turning", "blocked");
  int status = 0;
  for (const Variant& v : variants) {
    std::uint32_t total_contacts = 0;
    double total_distance = 0.0;
    for (const std::string& w : worlds) {
      for (int spawn : spawns) {
        for (std::uint64_t seed : seeds) {
          bcnav::tools::nav_eval::RunConfig rc;
          rc.world = w;
          rc.spawn = spawn;
          rc.seconds = seconds;
          rc.policy_seed = seed;
          rc.laser_rays = rays;
          rc.laser_noise_m = noise;
          rc.policy = v.policy;
          rc.cells = v.cells;
          rc.sampling = *sampling;
          if (front_half_angle_deg > 0.0) {
            rc.laser.front_half_angle_rad = front_half_angle_deg * 3.14159265358979323846 / 180.0;
          }
          std::string label = bcnav::tools::nav_eval::to_string(v.policy);
          if (v.policy != PolicyKind::kLaser) {
            label += std::string("/") + bcnav::fw::cells::to_string(v.cells);
          }
          try {
            const auto r = bcnav::tools::nav_eval::run_closed_loop(rc);
            std::printf("%-18s %-18s %5d %5llu %9u %10.1f %10.2f %8.3f %8.3f\n", w.c_str(),
                        label.c_str(), spawn, static_cast<unsigned long long>(seed), r.contacts,
                        r.distance_m, r.contacts_per_100m(), r.turning_fraction,
                        r.blocked_fraction);
            std::fflush(stdout);
            total_contacts += r.contacts;
            total_distance += r.distance_m;
          } catch (const std::exception& e) {
            std::fprintf(stderr, "bcnav-nav-eval: %s spawn %d: %s\n", w.c_str(), spawn, e.what());
            status = 1;
          }
        }
      }
    }
    std::printf(
        "%-18s %-18s %5s %5s %9u %10.1f %10.2f\n", "TOTAL",
        (std::string(bcnav::tools::nav_eval::to_string(v.policy)) +
         (v.policy != PolicyKind::kLaser ? std::string("/") + bcnav::fw::cells::to_string(v.cells)
                                         : std::string()))
            .c_str(),
        "", "", total_contacts, total_distance,
        total_distance > 0.0 ? 100.0 * total_contacts / total_distance : 0.0);
  }
  return status;
}
