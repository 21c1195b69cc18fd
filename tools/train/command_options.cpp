// bcnav-train's command line with CLI11 (command_options.hpp).
#include "tools/train/command_options.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstring>

#include "firmware_like/cells/cell_kind.hpp"
#include "firmware_like/cells/front_cells.hpp"
#include "firmware_like/nn/convnet/convnet.hpp"
#include "firmware_like/nn/optimizer.hpp"

namespace bcnav::tools::train {

bool parse_command(int argc, char** argv, CommandOptions& o, int& exit_code, std::FILE* out,
                   std::FILE* err) {
  for (int i = 0; i < argc; ++i) o.command_line.emplace_back(argv[i]);
  o.eval = argc > 1 && std::strcmp(argv[1], "eval") == 0;
  CLI::App app{o.eval ? "bcnav-train eval: score frozen weights on recordings (no training): "
                        "all-cell, front-cell and cell-0 MSE, the per-cell-mean predictor's MSE "
                        "and blocked-ahead agreement"
                      : "bcnav-train: offline minibatch training of the CNN on recorded runs "
                        "(MCAP files or bcnav-experiment folders), validated on held-out worlds; "
                        "`bcnav-train eval --help` for scoring frozen weights"};
  app.name(o.eval ? "bcnav-train eval" : "bcnav-train");

  std::string cells = "b8", sampling = "ray", net = "conv";
  std::vector<std::string> world_of;
  o.input.phases = {o.eval ? "test" : "train"};
  app.add_option("INPUT", o.inputs, "MCAP recordings and/or experiment folders")->required();
  app.add_option("--phases", o.input.phases,
                 "experiment folders: the runs of these phases (train, test)")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--variants", o.input.variants,
                 "experiment folders: only runs of these variants (b8, laser, blind, ...); "
                 "default all")
      ->delimiter(',');
  app.add_option("--world-of", world_of,
                 "FILE=NAME: the world of a recording given directly (default: its file name)");
  app.add_option("--cells", cells, "labels: b8 | b12 | b24 | g24 | hd12")
      ->check(CLI::IsMember({"b8", "b12", "b24", "g24", "hd12"}))
      ->capture_default_str();
  app.add_option("--sampling", sampling, "a boundary cell's distance: ray | sector-min")
      ->check(CLI::IsMember({"ray", "sector-min"}))
      ->capture_default_str();
  app.add_option("--k", o.samples.labels.k, "boundary-cell constant k (1 within sqrt(k) m)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--frame-rate", o.samples.frame_rate_hz,
                 "at most this many frames per simulated second (0 = every frame)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--max-age", o.samples.max_age_s,
                 "seconds a scan or pose may be older than its frame (the input monitor's 2 "
                 "periods at 20 Hz)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_flag("--allow-damage", o.samples.allow_damage,
               "use what is readable of damaged recordings (warnings) instead of stopping");
  app.add_option("--net", net, "network: conv | paper | small | authors")
      ->check(CLI::IsMember({"conv", "paper", "small", "authors"}))
      ->capture_default_str();
  CLI::Option* net_input =
      app.add_option("--net-input", o.model.conv_input, "conv: input width = height, pixels")
          ->check(CLI::Range(16, 256))
          ->capture_default_str();
  app.add_option("--threads", o.model.network.threads, "paper, small, authors: threads")
      ->check(CLI::Range(1, 16))
      ->capture_default_str();
  fw::nn::OptimizerConfig& opt = o.model.conv.optimizer;
  app.add_option("--ema", opt.ema,
                 "conv: decay of the weight average inference uses (0 = the trained weights); "
                 "eval: give the value the network was trained with")
      ->check(CLI::Range(0.0, 0.99999))
      ->capture_default_str();

  std::string optimizer = "adamw", schedule = "cosine", loss = "mse", augment = "none";
  double rear_weight = 1.0;
  std::vector<std::string> conv_only;
  bool no_progress = false;
  if (o.eval) {
    app.add_option("--weights", o.weights, "the weights to score")->required();
    app.add_option("--json", o.json_path, "also write the metrics here (JSON)");
    app.add_option("--means-from", o.means_from,
                   "a training summary.json: the per-cell-mean predictor uses its training "
                   "labels' means (default: the means of the evaluated labels)");
  } else {
    app.add_option("--epochs", o.epochs, "passes over the training samples")
        ->check(CLI::Range(1, 100000))
        ->capture_default_str();
    app.add_option("--batch", o.batch, "minibatch size")
        ->check(CLI::Range(1, 256))
        ->capture_default_str();
    app.add_option("--lr", opt.learning_rate, "learning rate (the peak, with a schedule)")
        ->check(CLI::Range(1e-7, 1.0))
        ->capture_default_str();
    app.add_option("--optimizer", optimizer, "conv: adamw | adam | sgd (Nesterov)")
        ->check(CLI::IsMember({"adamw", "adam", "sgd"}))
        ->capture_default_str();
    app.add_option("--weight-decay", opt.weight_decay, "conv: weight decay (AdamW: decoupled)")
        ->check(CLI::Range(0.0, 0.5))
        ->capture_default_str();
    app.add_option("--lr-schedule", schedule,
                   "conv: constant | cosine | step, over all the run's updates")
        ->check(CLI::IsMember({"constant", "cosine", "step"}))
        ->capture_default_str();
    app.add_option("--warmup", opt.warmup_steps, "conv: updates of linear learning-rate warm-up")
        ->capture_default_str();
    app.add_option("--loss", loss, "conv: mse | bce (on the sigmoid outputs)")
        ->check(CLI::IsMember({"mse", "bce"}))
        ->capture_default_str();
    app.add_option("--rear-weight", rear_weight,
                   "conv, boundary cells: loss weight of the cells more than 45 degrees off "
                   "ahead (1 = every cell alike), as bcnav-controller's")
        ->check(CLI::Range(0.0, 1.0))
        ->capture_default_str();
    app.add_option("--augment", augment,
                   "none | default | key=value list (flip, brightness, contrast, gamma, "
                   "saturation, hue, channel_shuffle, grayscale, noise)")
        ->capture_default_str();
    app.add_option("--seed", o.seed, "initial weights, shuffling, augmentation, --val-fraction")
        ->capture_default_str();
    app.add_option("--val-worlds", o.val_worlds, "worlds held out for validation (a,b)")
        ->delimiter(',');
    app.add_option("--val-fraction", o.val_fraction,
                   "instead: this fraction of the worlds, chosen by --seed")
        ->check(CLI::Range(0.0, 0.99))
        ->capture_default_str();
    app.add_option("--out", o.out_dir, "output folder")->capture_default_str();
    app.add_flag("--no-progress", no_progress, "no progress bar on stderr");
    conv_only = {"--optimizer", "--weight-decay", "--lr-schedule", "--warmup",
                 "--loss",      "--ema",          "--rear-weight"};
  }

  try {
    // argv[1] "eval" is the mode, not an INPUT.
    std::vector<std::string> args;
    for (int i = argc - 1; i >= (o.eval ? 2 : 1); --i) args.emplace_back(argv[i]);
    app.parse(args);
  } catch (const CLI::CallForHelp&) {
    std::fputs(app.help().c_str(), out);
    exit_code = 0;
    return false;
  } catch (const CLI::ParseError& e) {
    std::fprintf(err, "%s: %s\nRun with --help for more information.\n", app.get_name().c_str(),
                 e.what());
    exit_code = 2;
    return false;
  }
  auto fail = [&](const std::string& why) {
    std::fprintf(err, "%s: %s\n", app.get_name().c_str(), why.c_str());
    exit_code = 2;
    return false;
  };
  o.progress = !no_progress;
  o.samples.labels.kind = *fw::cells::parse_cell_kind(cells);
  o.samples.labels.sampling = *fw::cells::parse_range_sampling(sampling);
  o.cells = cells;
  o.net = *fw::nn::parse_shape(net);
  o.net_input_given = net_input->count() > 0;
  opt.kind = *fw::nn::parse_optimizer(optimizer);
  opt.schedule = *fw::nn::parse_lr_schedule(schedule);
  o.model.conv.loss = *fw::nn::parse_loss(loss);
  o.model.conv.batch = o.batch;
  o.model.network.seed = o.seed;
  o.model.network.train.learning_rate = opt.learning_rate;
  if (o.net != fw::nn::Shape::kConv) {
    for (const std::string& name : conv_only) {
      if (app.count(name) > 0) {
        return fail(name +
                    " is for --net conv (the paper's networks train with SGD-Nesterov, "
                    "--lr only)");
      }
    }
    if (net_input->count() > 0) return fail("--net-input is for --net conv");
  }
  if (!o.eval && app.count("--rear-weight") > 0) {
    if (!fw::cells::is_boundary(o.samples.labels.kind))
      return fail("--rear-weight is for boundary cells (b8, b12, b24)");
    o.model.conv.output_weights = fw::cells::front_cell_weights(o.samples.labels.kind, rear_weight);
  }
  if (auto e = fw::learn::parse_augment(augment, o.augment)) return fail("--augment: " + *e);
  if (!o.val_worlds.empty() && o.val_fraction > 0.0) {
    return fail("--val-worlds and --val-fraction: give one or the other");
  }
  try {
    for (const std::string& w : world_of) o.input.world_of.push_back(parse_world_of(w));
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  return true;
}

}  // namespace bcnav::tools::train
