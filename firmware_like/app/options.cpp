#include "app/options.hpp"

#include <CLI/CLI.hpp>
#include <cmath>
#include <map>

namespace bcnav::fw::app {

bool parse_options(int argc, char** argv, Options& o, int& exit_code) {
  CLI::App app{
      "bcnav-controller: the robot's controller - fixed-rate loop, spatial cells, online CNN, "
      "navigation, failsafe - over a HAL board (DDS to bcnav-sim or a robot, or the simulation "
      "in-process)"};
  std::string board = "dds", clock = "lockstep", cells = "b8", mode = "train-laser",
              infer = "float", policy = "paper", net = "paper", sampling = "ray";
  control::ControllerConfig& c = o.controller;

  app.add_option("--hal", board,
                 "board: dds (bcnav-sim or a robot) | loopback (in-process sim) | replay (a "
                 "recorded lockstep run, --recording)")
      ->check(CLI::IsMember({"dds", "loopback", "replay"}))
      ->capture_default_str();
  app.add_option("--clock", clock, "lockstep (the simulation's clock) | realtime (CLOCK_MONOTONIC)")
      ->check(CLI::IsMember({"lockstep", "realtime"}))
      ->capture_default_str();
  app.add_option("--cells", cells, "labels the CNN learns: b8 | b12 | b24 | g24 | hd12")
      ->check(CLI::IsMember({"b8", "b12", "b24", "g24", "hd12"}))
      ->capture_default_str();
  app.add_option("--mode", mode,
                 "train-laser (laser drives, CNN trains) | train-cnn (CNN drives and trains, "
                 "safety layer) | test (CNN drives alone, no training)")
      ->check(CLI::IsMember({"train-laser", "train-cnn", "test"}))
      ->capture_default_str();
  app.add_option("--policy", policy,
                 "driver in train-cnn and test: paper (the paper's rule on the CNN) | clearance "
                 "(ours, on the CNN) | laser (baseline: the laser policy) | blind (baseline: "
                 "ignores perception)")
      ->check(CLI::IsMember({"paper", "clearance", "laser", "blind"}))
      ->capture_default_str();
  app.add_option("--infer", infer, "inference: float | int8 (requantized after every update)")
      ->check(CLI::IsMember({"float", "int8"}))
      ->capture_default_str();
  app.add_option("--net", net, "network shape: paper | authors | small (128x128 input)")
      ->check(CLI::IsMember({"paper", "authors", "small"}))
      ->capture_default_str();
  app.add_option("--sampling", sampling,
                 "a boundary cell's distance: ray (the ray in its direction, the paper) | "
                 "sector-min (minimum over its sector)")
      ->check(CLI::IsMember({"ray", "sector-min"}))
      ->capture_default_str();
  app.add_option("--k", c.labels.k, "boundary-cell constant k (1 within sqrt(k) m)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--weights", o.weights, "load these weights before starting");
  app.add_option("--save-weights", o.save_weights, "save the master weights here at exit");
  app.add_option("--domain", o.domain, "DDS domain id")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  app.add_option("--seed", c.seed, "seed of the policies' random turns")->capture_default_str();
  app.add_option("--net-seed", o.net_seed, "seed of the initial weights and dropout")
      ->capture_default_str();
  app.add_option("--duration", o.duration_s, "seconds of control time to run; 0 = until stopped")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--rate", c.rate_hz, "loop rate in real time, Hz (lockstep: the simulation's)")
      ->check(CLI::Range(1.0, 1000.0))
      ->capture_default_str();
  app.add_option("--train-rate", c.train_rate_hz, "training samples per second")
      ->check(CLI::Range(0.01, 100.0))
      ->capture_default_str();
  app.add_option("--lr", o.train.learning_rate, "SGD learning rate (0, 1]")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            double v = 0.0;
            try {
              v = std::stod(text);
            } catch (const std::exception&) {
              return "not a number: " + text;
            }
            return v > 0.0 && v <= 1.0 ? "" : "must be in (0, 1], got " + text;
          },
          "(0, 1]"))
      ->capture_default_str();
  app.add_option("--momentum", o.train.momentum, "Nesterov momentum")
      ->check(CLI::Range(0.0, 0.999))
      ->capture_default_str();
  app.add_option("--passes", o.train.passes, "SGD passes per training sample")
      ->check(CLI::Range(1, 16))
      ->capture_default_str();
  app.add_option("--threads", o.nn_threads, "threads per network (1 = the calling thread)")
      ->check(CLI::Range(1, 16))
      ->capture_default_str();
  app.add_option("--stale-scan", c.monitor.scanner_stale_periods,
                 "the scan is stale after this many periods")
      ->capture_default_str();
  app.add_option("--stale-camera", c.monitor.camera_stale_periods,
                 "the camera is stale after this many periods")
      ->capture_default_str();
  app.add_option("--stale-pose", c.monitor.pose_stale_periods,
                 "the pose is stale after this many periods")
      ->capture_default_str();
  app.add_option("--lockstep-patience", o.lockstep_patience_s,
                 "lockstep: seconds to wait for the simulation before saying it is late")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_flag("--rt", o.rt,
               "SCHED_FIFO and mlockall for the control thread (falls back if not allowed)");
  app.add_option("--rt-priority", o.rt_priority, "SCHED_FIFO priority with --rt")
      ->check(CLI::Range(1, 99))
      ->capture_default_str();
  app.add_option("--log", o.log_path, "event log (CSV): drive commands, training losses, ...");
  app.add_option("--stats", o.stats_path, "summary (JSON) at exit");
  app.add_flag("--score-untrained", o.score_untrained,
               "an untrained copy of the network scores every training frame too (event log)");
  app.add_option("--print-every", o.print_every_s,
                 "seconds of control time between status lines; 0 = quiet")
      ->capture_default_str();
  app.add_option("--world", o.world, "loopback: built-in world name or world file");
  app.add_option("--spawn", o.spawn, "loopback: spawn pose index")->capture_default_str();
  app.add_option("--sim-seed", o.sim_seed, "loopback: seed of the simulated sensors' noise")
      ->capture_default_str();
  app.add_option("--recording", o.recording,
                 "replay: the MCAP recording of a lockstep run; the commands are compared with "
                 "the recorded ones (exit code 3 on a divergence)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    exit_code = app.exit(e);
    return false;
  }
  o.board = board == "dds"        ? BoardKind::kDds
            : board == "loopback" ? BoardKind::kLoopback
                                  : BoardKind::kReplay;
  if ((o.board == BoardKind::kReplay) != !o.recording.empty()) {
    exit_code = app.exit(CLI::ValidationError(
        "--recording", o.board == BoardKind::kReplay ? "--hal replay needs --recording FILE"
                                                     : "--recording needs --hal replay"));
    return false;
  }
  // A recording is replayed tick by tick: always lockstep, as fast as the controller runs.
  o.lockstep = clock == "lockstep" || o.board != BoardKind::kDds;
  c.labels.kind = *cells::parse_cell_kind(cells);
  c.labels.sampling = *cells::parse_range_sampling(sampling);
  c.mode = *control::parse_mode(mode);
  c.cnn_policy = *control::parse_cnn_policy(policy);
  c.inference = infer == "int8" ? control::Inference::kInt8 : control::Inference::kFloat;
  o.net = *nn::parse_shape(net);
  if (o.net == nn::Shape::kSmall) {
    c.monitor.image_width = 128;
    c.monitor.image_height = 128;
  }
  return true;
}

}  // namespace bcnav::fw::app
