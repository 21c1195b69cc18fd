#include "firmware_like/app/options.hpp"

#include <CLI/CLI.hpp>
#include <cmath>
#include <map>
#include <vector>

#include "firmware_like/cells/cell_kind.hpp"
#include "firmware_like/cells/front_cells.hpp"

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
  app.add_option("--net", net,
                 "network shape: paper | authors | small (128x128 input) | conv (5 conv + batch "
                 "norm layers, minibatch training; --net-input pixels)")
      ->check(CLI::IsMember({"paper", "authors", "small", "conv"}))
      ->capture_default_str();
  app.add_option("--net-input", o.model.conv_input, "conv: input width = height, pixels")
      ->check(CLI::Range(16, 256))
      ->capture_default_str();
  std::string optimizer = "adamw", schedule = "constant", loss = "mse", rule = "reservoir",
              augment = "none";
  int replay_n = 0;
  app.add_option("--optimizer", optimizer, "conv: sgd (Nesterov) | adam | adamw")
      ->check(CLI::IsMember({"sgd", "adam", "adamw"}))
      ->capture_default_str();
  app.add_option("--weight-decay", o.model.conv.optimizer.weight_decay,
                 "conv: weight decay (AdamW: decoupled)")
      ->check(CLI::Range(0.0, 0.5))
      ->capture_default_str();
  app.add_option("--lr-schedule", schedule, "conv: constant | cosine | step (over --lr-steps)")
      ->check(CLI::IsMember({"constant", "cosine", "step"}))
      ->capture_default_str();
  app.add_option("--lr-steps", o.model.conv.optimizer.total_steps,
                 "conv: updates over which the schedule falls (counted from the first run)")
      ->capture_default_str();
  app.add_option("--warmup", o.model.conv.optimizer.warmup_steps,
                 "conv: updates of linear learning-rate warm-up")
      ->capture_default_str();
  app.add_option("--ema", o.model.conv.optimizer.ema,
                 "conv: decay of the weight average inference uses; 0 = the trained weights")
      ->check(CLI::Range(0.0, 0.99999))
      ->capture_default_str();
  app.add_option("--loss", loss, "conv: mse | bce (on the sigmoid outputs)")
      ->check(CLI::IsMember({"mse", "bce"}))
      ->capture_default_str();
  double rear_weight = 1.0;
  app.add_option("--rear-weight", rear_weight,
                 "conv, boundary cells: loss weight of the cells more than 45 degrees off ahead "
                 "(the camera sees +-28 degrees; 1 = every cell alike)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--batch", o.replay_options.batch, "replay: minibatch size B")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  app.add_option("--replay", replay_n,
                 "replay buffer of N frames (0 = off: train on each sample once, the paper)")
      ->check(CLI::Range(0, 200000))
      ->capture_default_str();
  app.add_option("--replay-rule", rule,
                 "replay: ring (the newest N) | reservoir (a uniform "
                 "sample of all frames seen, so older worlds stay)")
      ->check(CLI::IsMember({"ring", "reservoir"}))
      ->capture_default_str();
  app.add_option("--updates", o.replay_options.updates,
                 "replay, lockstep: minibatch updates per new training frame (K)")
      ->check(CLI::Range(0, 64))
      ->capture_default_str();
  app.add_option(
      "--replay-file", o.replay_options.file,
      "replay: load the buffer from here at start (if the file exists), save it at exit");
  app.add_option("--augment", augment,
                 "replay: none | default | key=value list (flip, brightness, contrast, gamma, "
                 "saturation, hue, channel_shuffle, grayscale, noise)")
      ->capture_default_str();
  app.add_option("--sampling", sampling,
                 "a boundary cell's distance: ray (the ray in its direction, the paper) | "
                 "sector-min (minimum over its sector)")
      ->check(CLI::IsMember({"ray", "sector-min"}))
      ->capture_default_str();
  app.add_option("--approach-min", c.laser_policy.approach_min_m,
                 "laser policy: each forward leg ends at a distance drawn in [this, 2 m] "
                 "instead of at 2 m, so training frames show walls close up; 0 = the paper's rule")
      ->check(CLI::Range(0.0, 2.0))
      ->capture_default_str();
  app.add_option("--k", c.labels.k, "boundary-cell constant k (1 within sqrt(k) m)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--weights", o.weights, "load these weights before starting");
  app.add_option("--save-weights", o.save_weights, "save the master weights here at exit");
  app.add_option("--domain", o.domain, "DDS domain id")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  app.add_option("--secure", o.secure_dir,
                 "--hal dds: DDS-Security folder (tools/make-secure-dir.sh); authenticate as the "
                 "controller identity");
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
  auto fail = [&](const char* option, const std::string& why) {
    exit_code = app.exit(CLI::ValidationError(option, why));
    return false;
  };
  nn::OptimizerConfig& opt = o.model.conv.optimizer;
  opt.kind = *nn::parse_optimizer(optimizer);
  opt.learning_rate = o.train.learning_rate;
  opt.momentum = o.train.momentum;
  opt.schedule = *nn::parse_lr_schedule(schedule);
  o.model.conv.loss = *nn::parse_loss(loss);
  o.model.conv.batch = o.replay_options.batch;
  if (o.net == nn::Shape::kConv) {
    c.monitor.image_width = static_cast<std::uint16_t>(o.model.conv_input);
    c.monitor.image_height = static_cast<std::uint16_t>(o.model.conv_input);
    if (const std::string e = nn::check(opt); !e.empty()) return fail("--lr-schedule", e);
    if (app.count("--rear-weight") > 0) {
      if (!cells::is_boundary(c.labels.kind))
        return fail("--rear-weight", "is for boundary cells (b8, b12, b24)");
      o.model.conv.output_weights = cells::front_cell_weights(c.labels.kind, rear_weight);
    }
  } else if (app.count("--optimizer") + app.count("--lr-schedule") + app.count("--lr-steps") +
                 app.count("--warmup") + app.count("--loss") + app.count("--ema") +
                 app.count("--weight-decay") + app.count("--net-input") +
                 app.count("--rear-weight") >
             0) {
    return fail("--net",
                "--optimizer, --lr-schedule, --lr-steps, --warmup, --loss, --ema, "
                "--weight-decay, --rear-weight and --net-input are for --net conv (the paper's "
                "networks train with SGD-Nesterov at their own input size)");
  }
  o.replay = replay_n > 0;
  o.replay_options.buffer.capacity = replay_n > 0 ? replay_n : 1;
  o.replay_options.buffer.rule = *learn::parse_replay_rule(rule);
  o.replay_options.buffer.seed = o.net_seed;
  if (auto e = learn::parse_augment(augment, o.replay_options.augment))
    return fail("--augment", *e);
  if (!o.replay && (o.replay_options.augment.any() || !o.replay_options.file.empty())) {
    return fail("--augment", "--augment and --replay-file need --replay N");
  }
  return true;
}

}  // namespace bcnav::fw::app
