// bcnav-train's training: samples from the recordings, the split by world, E epochs of shuffled
// minibatches, validation after each epoch, and the outputs (weights.bcnw, best.bcnw,
// summary.json, curve.png).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>

#include "bcnav_version.hpp"
#include "firmware_like/cells/cell_kind.hpp"
#include "firmware_like/nn/optimizer.hpp"
#include "tools/train/commands.hpp"
#include "tools/train/epoch_trainer.hpp"
#include "tools/train/evaluation.hpp"
#include "tools/train/input_error.hpp"
#include "tools/train/learning_curve.hpp"
#include "tools/train/metrics_json.hpp"
#include "tools/train/progress_bar.hpp"
#include "tools/train/run_setup.hpp"
#include "tools/train/world_split.hpp"

namespace bcnav::tools::train {
namespace {

using nlohmann::json;

std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string percent(double v) {
  return std::isfinite(v) ? fixed(100.0 * v, 1) + "%" : "-";
}

json options_json(const CommandOptions& o, int side) {
  const fw::nn::OptimizerConfig& opt = o.model.conv.optimizer;
  json j = {{"cells", o.cells},
            {"sampling", fw::cells::to_string(o.samples.labels.sampling)},
            {"k", o.samples.labels.k},
            {"frame_rate_hz", o.samples.frame_rate_hz},
            {"max_age_s", o.samples.max_age_s},
            {"allow_damage", o.samples.allow_damage},
            {"phases", o.input.phases},
            {"variants", o.input.variants},
            {"net", fw::nn::to_string(o.net)},
            {"net_input", side},
            {"epochs", o.epochs},
            {"batch", o.batch},
            {"lr", opt.learning_rate},
            {"seed", o.seed},
            {"augment", fw::learn::describe(o.augment)},
            {"val_worlds", o.val_worlds},
            {"val_fraction", o.val_fraction}};
  if (o.net == fw::nn::Shape::kConv) {
    j["optimizer"] = fw::nn::to_string(opt.kind);
    j["weight_decay"] = opt.weight_decay;
    j["lr_schedule"] = fw::nn::to_string(opt.schedule);
    j["lr_steps"] = opt.total_steps;
    j["warmup"] = opt.warmup_steps;
    j["ema"] = opt.ema;
    j["loss"] = fw::nn::to_string(o.model.conv.loss);
    // Per cell; empty: every cell weighs 1.
    j["cell_weights"] = o.model.conv.output_weights;
  }
  return j;
}

void save_weights(const fw::nn::Model& model, const std::string& path) {
  if (auto e = model.save(path)) throw std::runtime_error(e->message);
}

}  // namespace

int run_train(const CommandOptions& given, std::FILE* out, std::FILE* err) {
  CommandOptions o = given;
  const int side = network_input_side(o);
  const int cells = fw::cells::cell_count(o.samples.labels.kind);
  const auto t_start = std::chrono::steady_clock::now();
  LoadedSamples data = load_samples(o, side, err);
  const SampleSet& set = data.set;
  const WorldSplit split = split_by_world(set, o.val_worlds, o.val_fraction, o.seed);
  if (split.train.empty()) {
    throw InputError("no training samples: every world with samples is held out for validation");
  }
  const bool have_val = !split.val.empty();
  const int updates = updates_per_epoch(split.train.size(), o.batch);
  fw::nn::OptimizerConfig& opt = o.model.conv.optimizer;
  opt.total_steps = static_cast<std::uint64_t>(updates) * static_cast<std::uint64_t>(o.epochs);
  std::unique_ptr<fw::nn::Model> model = make_network(o, cells, side);

  EpochTrainerConfig tc;
  tc.batch = o.batch;
  tc.augment = o.augment;
  tc.mirror_ok = fw::cells::is_boundary(o.samples.labels.kind);
  tc.seed = o.seed;
  EpochTrainer trainer(*model, set, split.train, tc);
  const std::vector<float> means = label_means(set, split.train);

  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  if (ec) throw std::runtime_error(o.out_dir + ": cannot create the folder: " + ec.message());
  const std::string dir = o.out_dir + "/";

  std::string val_names;
  for (const auto& w : split.val_worlds) val_names += (val_names.empty() ? "" : ",") + w;
  std::fprintf(err,
               "bcnav-train: %s, %zu training samples (%zu worlds), %zu validation samples (%s), "
               "%d epochs of %d updates of batch %d\n",
               model->describe().c_str(), split.train.size(),
               set.worlds().size() - split.val_worlds.size(), split.val.size(),
               have_val ? val_names.c_str() : "no validation worlds", o.epochs, updates,
               trainer.batch());

  ProgressBar bar(err, o.progress && ::isatty(::fileno(err)) != 0, o.epochs, updates);
  json epochs = json::array();
  std::vector<CurvePoint> curve;
  double best = std::numeric_limits<double>::infinity();
  int best_epoch = 0;
  PredictionMetrics last{};
  std::vector<float> last_predictions;
  for (int epoch = 1; epoch <= o.epochs; ++epoch) {
    const auto t0 = std::chrono::steady_clock::now();
    const double loss =
        trainer.run_epoch([&](int update, double running) { bar.update(epoch, update, running); });
    bar.clear();
    const double train_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    PredictionMetrics m;
    if (have_val) {
      last_predictions = predict(*model, set, split.val);
      m = score(set, split.val, last_predictions, means, o.cells);
    }
    last = m;
    const std::uint64_t step =
        static_cast<std::uint64_t>(epoch) * static_cast<std::uint64_t>(updates);
    const double lr = o.net == fw::nn::Shape::kConv ? fw::nn::learning_rate(opt, step)
                                                    : static_cast<double>(opt.learning_rate);
    const bool improved = have_val && std::isfinite(m.front_mse) && m.front_mse < best;
    if (improved) {
      best = m.front_mse;
      best_epoch = epoch;
      save_weights(*model, dir + "best.bcnw");
    }
    const double epoch_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::fprintf(out,
                 "epoch %d/%d  train %s  val mse %s front %s cell0 %s mean-pred %s "
                 "blocked-right %s  lr %.3g  %.1f s%s\n",
                 epoch, o.epochs, fixed(loss, 5).c_str(), fixed(m.mse, 5).c_str(),
                 fixed(m.front_mse, 5).c_str(), fixed(m.cell0_mse, 5).c_str(),
                 fixed(m.mean_baseline_mse, 5).c_str(), percent(m.blocked_rates.right).c_str(), lr,
                 epoch_s, improved ? "  (best)" : "");
    std::fflush(out);
    epochs.push_back({{"epoch", epoch},
                      {"train_loss", number_or_null(loss)},
                      {"lr_end", lr},
                      {"updates", step},
                      {"train_s", train_s},
                      {"s", epoch_s},
                      {"val", have_val ? to_json(m) : json(nullptr)}});
    curve.push_back({epoch, loss, have_val ? m.front_mse : std::nan("")});
  }
  save_weights(*model, dir + "weights.bcnw");
  if (!have_val) save_weights(*model, dir + "best.bcnw");  // nothing to choose by: the last

  json worlds = json::array();
  const std::vector<int> counts = set.counts_per_world();
  for (std::size_t w = 0; w < set.worlds().size(); ++w) {
    const bool held = std::find(split.val_worlds.begin(), split.val_worlds.end(),
                                set.worlds()[w]) != split.val_worlds.end();
    json jw = {
        {"world", set.worlds()[w]}, {"samples", counts[w]}, {"split", held ? "val" : "train"}};
    if (held) {
      std::vector<int> idx;
      std::vector<float> pred;
      for (std::size_t k = 0; k < split.val.size(); ++k) {
        if (set.world(static_cast<std::size_t>(split.val[k])) != static_cast<int>(w)) continue;
        idx.push_back(split.val[k]);
        const auto p =
            std::span(last_predictions)
                .subspan(k * static_cast<std::size_t>(cells), static_cast<std::size_t>(cells));
        pred.insert(pred.end(), p.begin(), p.end());
      }
      jw["final_val"] = to_json(score(set, idx, pred, means, o.cells));
    }
    worlds.push_back(jw);
  }
  json recordings = json::array();
  for (std::size_t i = 0; i < data.recordings.size(); ++i) {
    json r = to_json(data.recordings[i]);
    r["run"] = data.inputs[i].run;
    r["phase"] = data.inputs[i].phase;
    recordings.push_back(r);
  }
  const double total_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  json summary = {
      {"tool", "bcnav-train"},
      {"bcnav_version", kVersion},
      {"bcnav_revision", kRevision},
      {"command", o.command_line},
      {"options", options_json(o, side)},
      {"network", model->describe()},
      {"updates_per_epoch", updates},
      {"total_updates", model->train_steps()},
      {"samples",
       {{"total", set.size()}, {"train", split.train.size()}, {"val", split.val.size()}}},
      {"worlds", worlds},
      {"val_worlds", split.val_worlds},
      {"recordings", recordings},
      {"train_label_means", means},
      {"epochs", epochs},
      {"best",
       {{"epoch", have_val ? json(best_epoch) : json(nullptr)},
        {"val_front_mse", have_val ? number_or_null(best) : json(nullptr)},
        {"weights", "best.bcnw"},
        {"chosen_by",
         have_val ? "lowest validation front-cell MSE" : "no validation: the last epoch"}}},
      {"final",
       {{"epoch", o.epochs},
        {"train_loss", epochs.back()["train_loss"]},
        {"val", have_val ? to_json(last) : json(nullptr)},
        {"weights", "weights.bcnw"}}},
      {"wall_s", total_s}};
  write_json(dir + "summary.json", summary);
  // The per-cell-mean predictor's front MSE on validation, for the curve's reference line.
  double baseline_front = std::nan("");
  if (have_val) {
    std::vector<float> constant;
    for (std::size_t k = 0; k < split.val.size(); ++k) {
      constant.insert(constant.end(), means.begin(), means.end());
    }
    baseline_front = score(set, split.val, constant, {}, o.cells).front_mse;
  }
  write_learning_curve(dir + "curve.png", curve, baseline_front,
                       "bcnav-train: " + model->describe() + ", " + o.cells + ", validation " +
                           (have_val ? val_names : std::string("none")));
  std::fprintf(err,
               "bcnav-train: wrote %sweights.bcnw, %sbest.bcnw (epoch %d), %ssummary.json, "
               "%scurve.png in %.1f s\n",
               dir.c_str(), dir.c_str(), have_val ? best_epoch : o.epochs, dir.c_str(), dir.c_str(),
               total_s);
  return 0;
}

}  // namespace bcnav::tools::train
