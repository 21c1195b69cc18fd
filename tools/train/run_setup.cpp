// Samples and network for a run, shared by train and eval (run_setup.hpp).
#include "tools/train/run_setup.hpp"

#include "firmware_like/cells/cell_kind.hpp"
#include "firmware_like/nn/arch.hpp"
#include "firmware_like/nn/optimizer.hpp"
#include "tools/train/input_error.hpp"

namespace bcnav::tools::train {

int network_input_side(const CommandOptions& o) {
  switch (o.net) {
    case fw::nn::Shape::kConv:
      return o.model.conv_input;
    case fw::nn::Shape::kPaper:
      return fw::nn::paper_arch(8).in_w;
    case fw::nn::Shape::kAuthors:
      return fw::nn::authors_arch(8).in_w;
    case fw::nn::Shape::kSmall:
      return fw::nn::small_arch(8).in_w;
  }
  return 0;
}

LoadedSamples load_samples(const CommandOptions& o, int side, std::FILE* log) {
  const int cells = fw::cells::cell_count(o.samples.labels.kind);
  LoadedSamples data{SampleSet(side, cells), {}, {}};
  std::vector<std::string> notes;
  data.inputs = resolve_inputs(o.inputs, o.input, notes);
  if (log != nullptr) {
    for (const auto& n : notes) std::fprintf(log, "bcnav-train: note: %s\n", n.c_str());
  }
  for (const RecordingInput& in : data.inputs) {
    RecordingStats s = add_recording_samples(in.path, in.world, o.samples, data.set);
    if (log != nullptr) {
      std::fprintf(log, "bcnav-train: %s (%s): %d samples of %d frames", in.path.c_str(),
                   in.world.c_str(), s.samples, s.camera_frames);
      const int skipped =
          s.skipped_rate + s.skipped_no_input + s.skipped_stale + s.skipped_invalid_label;
      if (skipped > 0) {
        std::fprintf(log,
                     " (left out: %d by --frame-rate, %d without scan or pose before them, "
                     "%d with a stale scan or pose, %d with an invalid scan)",
                     s.skipped_rate, s.skipped_no_input, s.skipped_stale, s.skipped_invalid_label);
      }
      if (s.resized) {
        std::fprintf(log, "; %dx%d frames area-averaged to %dx%d", s.source_width, s.source_height,
                     side, side);
      }
      std::fprintf(log, "\n");
      if (s.recorded_targets_differing > 0) {
        std::fprintf(log,
                     "bcnav-train: warning: %s: %d of %d frames' labels differ from the targets "
                     "the controller recorded (other --cells, --sampling or --k than the run's?)\n",
                     in.path.c_str(), s.recorded_targets_differing, s.recorded_targets_compared);
      }
      for (const auto& w : s.warnings) std::fprintf(log, "bcnav-train: warning: %s\n", w.c_str());
    }
    data.recordings.push_back(std::move(s));
  }
  if (data.set.size() == 0) {
    throw InputError("no samples: the " + std::to_string(data.inputs.size()) +
                     " recording(s) gave no camera frame with a valid label after the filtering "
                     "(--frame-rate, --max-age)");
  }
  return data;
}

std::unique_ptr<fw::nn::Model> make_network(const CommandOptions& o, int cells, int side) {
  fw::nn::ModelOptions mo = o.model;
  mo.conv_input = side;
  mo.conv.batch = o.batch;
  if (o.net == fw::nn::Shape::kConv) {
    if (const std::string e = fw::nn::check(mo.conv.optimizer); !e.empty()) {
      throw InputError("the optimizer settings: " + e);
    }
  }
  try {
    return fw::nn::make_model(o.net, cells, mo);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("the network: ") + e.what());
  }
}

}  // namespace bcnav::tools::train
