// bcnav-sim: the simulated robot as a DDS node.
//   bcnav-sim --world NAME|FILE --clock lockstep|realtime --domain N --seed S
#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>

#include "hal/common/line_buffered_output.hpp"
#include "hal/common/stop_signal.hpp"
#include "idl/wire/participant.hpp"
#include "sim_backend/node/sim_node.hpp"
#include "sim_backend/world/world_loader.hpp"

namespace {

void write_stats_json(const std::string& path, const bcnav::sim::NodeStats& s,
                      const bcnav::sim::Simulation& sim, const bcnav::sim::NodeConfig& nc) {
  std::ofstream out(path);
  const auto& c = s.commands;
  out << "{\n"
      << "  \"world\": \"" << sim.world().name << "\",\n"
      << "  \"clock\": \"" << bcnav::sim::to_string(nc.clock) << "\",\n"
      << "  \"ticks\": " << s.ticks << ",\n"
      << "  \"sim_s\": " << s.sim_s << ",\n"
      << "  \"wall_s\": " << s.wall_s << ",\n"
      << "  \"published\": {\"scan\": " << s.scans << ", \"camera\": " << s.frames
      << ", \"pose\": " << s.poses << ", \"contact\": " << s.contact_samples
      << ", \"clock\": " << s.clock_samples << "},\n"
      << "  \"failed_writes\": " << s.failed_writes << ",\n"
      << "  \"resends\": " << s.resends << ",\n"
      << "  \"overruns\": " << s.overruns << ",\n"
      << "  \"skipped_periods\": " << s.skipped_periods << ",\n"
      << "  \"command_timeouts\": " << s.command_timeouts << ",\n"
      << "  \"contacts_total\": " << s.contacts_total << ",\n"
      << "  \"commands\": {\"received\": " << c.received << ", \"accepted\": " << c.accepted
      << ", \"duplicates\": " << c.duplicates << ", \"stale\": " << c.stale
      << ", \"future\": " << c.future << ", \"invalid\": " << c.invalid << ", \"lost\": " << c.lost
      << ", \"peer_resets\": " << c.peer_resets << ", \"foreign\": " << c.foreign << "},\n"
      << "  \"faults\": {\"drop_fraction\": " << nc.fault.drop_fraction
      << ", \"delay_ms\": " << nc.fault.delay_ms
      << ", \"delay_fraction\": " << nc.fault.delay_fraction
      << ", \"scans_dropped\": " << s.faults.scans_dropped
      << ", \"scans_delayed\": " << s.faults.scans_delayed
      << ", \"frames_dropped\": " << s.faults.frames_dropped
      << ", \"frames_delayed\": " << s.faults.frames_delayed
      << ", \"released_early\": " << s.faults.released_early
      << ", \"pending_at_exit\": " << s.faults.pending_at_exit << "}\n"
      << "}\n";
}

}  // namespace

int main(int argc, char** argv) {
  bcnav::hal::line_buffered_output();
  using namespace bcnav::sim;
  CLI::App app{"bcnav-sim: the simulated robot (Simbody physics, laser, camera) as a DDS node"};
  SimConfig sc;
  NodeConfig nc;
  std::string clock = "lockstep";
  double camera_rate = 10.0;
  double hfov_deg = sc.camera.hfov_rad * 180.0 / M_PI;
  std::string stats_path;
  bool quiet = false;

  sc.world = kDefaultWorld;
  app.add_option("--world", sc.world, "built-in world name or world file")->capture_default_str();
  app.add_option("--spawn", sc.spawn, "spawn pose index")->capture_default_str();
  app.add_option("--clock", clock, "lockstep | realtime")
      ->check(CLI::IsMember({"lockstep", "realtime"}))
      ->capture_default_str();
  app.add_option("--domain", nc.domain, "DDS domain id")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  app.add_option("--seed", sc.seed, "seed of the sensor noise")->capture_default_str();
  app.add_option("--rate", sc.rate_hz, "control period rate, Hz (scan, pose, clock)")
      ->check(CLI::Range(1.0, 1000.0))
      ->capture_default_str();
  app.add_option("--camera-rate", camera_rate, "camera rate, Hz (divides --rate)")
      ->check(CLI::Range(0.1, 1000.0))
      ->capture_default_str();
  app.add_option("--laser-rays", sc.laser.rays, "rays over 360 deg")
      ->check(CLI::Range(1, 1440))
      ->capture_default_str();
  app.add_option("--laser-range", sc.laser.range_max_m, "laser maximum range, m")
      ->capture_default_str();
  app.add_option("--laser-noise", sc.laser.noise_std_m, "laser range noise std, m")
      ->capture_default_str();
  app.add_option("--camera-width", sc.camera.width, "image width")
      ->check(CLI::Range(8, 256))
      ->capture_default_str();
  app.add_option("--camera-height", sc.camera.height, "image height")
      ->check(CLI::Range(8, 256))
      ->capture_default_str();
  app.add_option("--hfov-deg", hfov_deg, "camera horizontal field of view, deg")
      ->check(CLI::Range(10.0, 170.0))
      ->capture_default_str();
  app.add_option("--camera-noise", sc.camera.noise_std, "pixel noise std (8-bit units)")
      ->capture_default_str();
  app.add_option("--duration", nc.duration_s, "simulated seconds to run (0 = until SIGINT/SIGTERM)")
      ->capture_default_str();
  app.add_option("--print-every", nc.print_every_s, "simulated seconds between status lines")
      ->capture_default_str();
  app.add_option("--resend-after", nc.resend_after_s,
                 "lockstep: republish an unanswered tick after this many wall seconds")
      ->capture_default_str();
  app.add_option(
         "--command-timeout", nc.command_timeout_s,
         "realtime: stop the robot when the newest command is older than this; both clocks: "
         "a second controller may take the drive once the first is silent this long")
      ->capture_default_str();
  app.add_option("--peer-wait", nc.peer_wait_s,
                 "lockstep: wall seconds to wait for a controller's endpoints before tick 0")
      ->capture_default_str();
  app.add_option("--min-readers", nc.min_readers,
                 "lockstep: matched readers every sensor topic needs before tick 0 (2 with a "
                 "recorder beside the controller, so the recording starts at tick 0)")
      ->capture_default_str();
  app.add_option("--fault-drop", nc.fault.drop_fraction,
                 "fault injection: drop this fraction of the scan and camera samples (their seq "
                 "is consumed: the reader sees the gap); seeded by --seed")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--fault-delay-ms", nc.fault.delay_ms,
                 "fault injection, realtime: hold delayed scan and camera samples back this long")
      ->check(CLI::Range(0.0, FaultConfig::kMaxDelayMs))
      ->capture_default_str();
  app.add_option("--fault-delay-fraction", nc.fault.delay_fraction,
                 "fault injection, realtime: the fraction of the samples not dropped that are "
                 "delayed (default with --fault-delay-ms: all of them)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--stats", stats_path, "write run statistics as JSON to this file at exit");
  app.add_flag("--quiet", quiet, "no status lines");
  app.add_option("--secure", nc.secure_dir,
                 "DDS-Security folder (tools/make-secure-dir.sh): authenticate as the sim "
                 "identity; only authenticated, permitted peers read the sensors or drive");
  CLI11_PARSE(app, argc, argv);

  nc.clock = clock == "lockstep" ? ClockMode::kLockstep : ClockMode::kRealtime;
  nc.fault.seed = sc.seed;
  if (app.count("--fault-delay-ms") > 0 && app.count("--fault-delay-fraction") == 0) {
    nc.fault.delay_fraction = nc.fault.delay_ms > 0.0 ? 1.0 : 0.0;
  }
  if (const std::string why = check(nc.fault); !why.empty()) {
    std::fprintf(stderr, "bcnav-sim: --fault-*: %s\n", why.c_str());
    return 2;
  }
  if (nc.fault.delays() && nc.clock == ClockMode::kLockstep) {
    std::fprintf(stderr,
                 "bcnav-sim: --fault-delay-ms needs --clock realtime (lockstep waits for every "
                 "answer: a sample cannot be late there); --fault-drop works in both\n");
    return 2;
  }
  if (quiet) nc.print_every_s = 0.0;
  sc.camera.hfov_rad = hfov_deg * M_PI / 180.0;
  const double every = sc.rate_hz / camera_rate;
  sc.camera_every = static_cast<int>(std::lround(every));
  if (sc.camera_every < 1 || std::abs(every - sc.camera_every) > 1e-6) {
    std::fprintf(stderr, "bcnav-sim: --camera-rate %.3g must divide --rate %.3g\n", camera_rate,
                 sc.rate_hz);
    return 2;
  }

  bcnav::hal::install_stop_signals();
  bcnav::wire::warn_if_insecure("bcnav-sim", nc.secure_dir, nc.domain);
  try {
    Simulation sim(sc);
    SimNode node(sim, nc);
    std::printf(
        "[bcnav-sim] world %s (%s), clock %s, domain %d, %.0f Hz, camera %dx%d at %.1f Hz, "
        "laser %d rays\n",
        sim.world().name.c_str(), sim.world().source_path.c_str(), clock.c_str(), nc.domain,
        sc.rate_hz, sc.camera.width, sc.camera.height, camera_rate, sc.laser.rays);
    if (nc.fault.active()) std::printf("[bcnav-sim] faults: %s\n", describe(nc.fault).c_str());
    std::fflush(stdout);
    const NodeStats stats = node.run(bcnav::hal::stop_flag());
    std::printf(
        "[bcnav-sim] stopped after %llu ticks, %.2f s simulated in %.2f s wall (x%.1f); "
        "%llu resends, %llu overruns, %llu failed writes\n",
        static_cast<unsigned long long>(stats.ticks), stats.sim_s, stats.wall_s,
        stats.wall_s > 0 ? stats.sim_s / stats.wall_s : 0.0,
        static_cast<unsigned long long>(stats.resends),
        static_cast<unsigned long long>(stats.overruns),
        static_cast<unsigned long long>(stats.failed_writes));
    if (nc.fault.active()) {
      const FaultStats& f = stats.faults;
      std::printf(
          "[bcnav-sim] faults: scans %llu dropped, %llu delayed; camera frames %llu dropped, "
          "%llu delayed; %llu released early, %llu held at exit\n",
          static_cast<unsigned long long>(f.scans_dropped),
          static_cast<unsigned long long>(f.scans_delayed),
          static_cast<unsigned long long>(f.frames_dropped),
          static_cast<unsigned long long>(f.frames_delayed),
          static_cast<unsigned long long>(f.released_early),
          static_cast<unsigned long long>(f.pending_at_exit));
    }
    if (!stats_path.empty()) write_stats_json(stats_path, stats, sim, nc);
  } catch (const WorldError& e) {
    std::fprintf(stderr, "bcnav-sim: bad world: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bcnav-sim: %s\n", e.what());
    return 1;
  }
  return 0;
}
