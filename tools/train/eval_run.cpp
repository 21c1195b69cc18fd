// bcnav-train eval: a frozen network scored on recordings, per world and over all of them, in
// the measures the validation uses - how a network is judged on worlds it never saw.
#include <cmath>
#include <map>

#include "firmware_like/cells/cell_kind.hpp"
#include "firmware_like/nn/convnet/convnet_weights.hpp"
#include "tools/train/commands.hpp"
#include "tools/train/evaluation.hpp"
#include "tools/train/input_error.hpp"
#include "tools/train/metrics_json.hpp"
#include "tools/train/run_setup.hpp"

namespace bcnav::tools::train {
namespace {

using nlohmann::json;

std::string fixed(double v) {
  if (!std::isfinite(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.5f", v);
  return buf;
}

std::string percent(double v) {
  if (!std::isfinite(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f%%", 100.0 * v);
  return buf;
}

void print_row(std::FILE* out, const std::string& name, const PredictionMetrics& m) {
  std::fprintf(out, "%-22s %7d %9s %9s %9s %9s %9s %9s %9s\n", name.c_str(), m.frames,
               fixed(m.mse).c_str(), fixed(m.front_mse).c_str(), fixed(m.cell0_mse).c_str(),
               fixed(m.mean_baseline_mse).c_str(), percent(m.blocked_rates.right).c_str(),
               percent(m.blocked_rates.false_open).c_str(),
               percent(m.blocked_rates.false_blocked).c_str());
}

}  // namespace

int run_eval(const CommandOptions& given, std::FILE* out, std::FILE* err) {
  CommandOptions o = given;
  o.model.conv.optimizer.schedule = fw::nn::LrSchedule::kConstant;  // no training: no schedule
  const int cells = fw::cells::cell_count(o.samples.labels.kind);
  if (o.net == fw::nn::Shape::kConv && fw::nn::is_convnet_file(o.weights)) {
    fw::nn::ConvNetArch arch;
    if (auto e = fw::nn::read_convnet_arch(o.weights, arch)) throw InputError(e->message);
    if (arch.out != cells) {
      throw InputError("weights file " + o.weights + ": a network of " + std::to_string(arch.out) +
                       " outputs, --cells " + o.cells + " has " + std::to_string(cells));
    }
    if (o.net_input_given && arch.in != o.model.conv_input) {
      throw InputError("weights file " + o.weights + ": a network of " + std::to_string(arch.in) +
                       " px input, --net-input is " + std::to_string(o.model.conv_input));
    }
    o.model.conv_input = arch.in;
  }
  const int side = network_input_side(o);
  std::unique_ptr<fw::nn::Model> model = make_network(o, cells, side);
  if (auto e = model->load(o.weights)) throw InputError(e->message);

  LoadedSamples data = load_samples(o, side, err);
  const SampleSet& set = data.set;
  std::vector<int> all(set.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  const bool train_means = !o.means_from.empty();
  const std::vector<float> means =
      train_means ? read_train_label_means(o.means_from, cells) : label_means(set, all);
  const std::vector<float> predictions = predict(*model, set, all);
  const PredictionMetrics total = score(set, all, predictions, means, o.cells);

  std::fprintf(out, "bcnav-train eval: %s, weights %s, %s labels, %zu frames of %zu recording(s)\n",
               model->describe().c_str(), o.weights.c_str(), o.cells.c_str(), set.size(),
               data.recordings.size());
  std::fprintf(out, "per-cell-mean predictor: the means of %s\n",
               train_means
                   ? ("the training labels in " + o.means_from).c_str()
                   : "the evaluated labels themselves (--means-from for the training ones)");
  std::fprintf(out, "%-22s %7s %9s %9s %9s %9s %9s %9s %9s\n", "world", "frames", "mse", "front",
               "cell0", "mean-pred", "blk-right", "false-opn", "false-blk");
  json per_world = json::object();
  for (std::size_t w = 0; w < set.worlds().size(); ++w) {
    std::vector<int> idx;
    std::vector<float> pred;
    for (std::size_t i = 0; i < set.size(); ++i) {
      if (set.world(i) != static_cast<int>(w)) continue;
      idx.push_back(static_cast<int>(i));
      const auto p =
          std::span(predictions)
              .subspan(i * static_cast<std::size_t>(cells), static_cast<std::size_t>(cells));
      pred.insert(pred.end(), p.begin(), p.end());
    }
    const PredictionMetrics m = score(set, idx, pred, means, o.cells);
    print_row(out, set.worlds()[w], m);
    per_world[set.worlds()[w]] = to_json(m);
  }
  print_row(out, "all", total);
  std::fflush(out);

  if (!o.json_path.empty()) {
    json recordings = json::array();
    for (std::size_t i = 0; i < data.recordings.size(); ++i) {
      json r = to_json(data.recordings[i]);
      r["run"] = data.inputs[i].run;
      r["phase"] = data.inputs[i].phase;
      recordings.push_back(r);
    }
    const json j = {{"tool", "bcnav-train eval"},
                    {"command", o.command_line},
                    {"weights", o.weights},
                    {"network", model->describe()},
                    {"cells", o.cells},
                    {"sampling", fw::cells::to_string(o.samples.labels.sampling)},
                    {"k", o.samples.labels.k},
                    {"means", train_means ? "training labels (" + o.means_from + ")"
                                          : std::string("evaluated labels")},
                    {"label_means", means},
                    {"recordings", recordings},
                    {"per_world", per_world},
                    {"all", to_json(total)}};
    write_json(o.json_path, j);
    std::fprintf(err, "bcnav-train eval: wrote %s\n", o.json_path.c_str());
  }
  return 0;
}

}  // namespace bcnav::tools::train
