// summary.json / eval --json pieces and the training-means reader (metrics_json.hpp).
#include "tools/train/metrics_json.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "tools/train/input_error.hpp"

namespace bcnav::tools::train {

using nlohmann::json;

json number_or_null(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

json to_json(const PredictionMetrics& m) {
  json j;
  j["frames"] = m.frames;
  j["mse"] = number_or_null(m.mse);
  j["front_mse"] = number_or_null(m.front_mse);
  j["cell0_mse"] = number_or_null(m.cell0_mse);
  j["mean_baseline_mse"] = number_or_null(m.mean_baseline_mse);
  j["blocked_ahead_rule"] = m.blocked_rule;
  j["blocked_ahead_right"] = number_or_null(m.blocked_rates.right);
  j["blocked_ahead_false_open"] = number_or_null(m.blocked_rates.false_open);
  j["blocked_ahead_false_blocked"] = number_or_null(m.blocked_rates.false_blocked);
  j["blocked_ahead_counts"] = {{"frames", m.blocked.frames},
                               {"right", m.blocked.right},
                               {"truly_blocked", m.blocked.truly_blocked},
                               {"false_open", m.blocked.false_open},
                               {"false_blocked", m.blocked.false_blocked}};
  return j;
}

json to_json(const RecordingStats& s) {
  return {{"path", s.path},
          {"world", s.world},
          {"camera_frames", s.camera_frames},
          {"samples", s.samples},
          {"skipped_frame_rate", s.skipped_rate},
          {"skipped_no_scan_or_pose", s.skipped_no_input},
          {"skipped_stale_scan_or_pose", s.skipped_stale},
          {"skipped_invalid_label", s.skipped_invalid_label},
          {"duplicate_frames", s.duplicate_frames},
          {"camera_width", s.source_width},
          {"camera_height", s.source_height},
          {"resized", s.resized},
          {"recorded_targets_compared", s.recorded_targets_compared},
          {"recorded_targets_differing", s.recorded_targets_differing},
          {"span_s", s.span_s},
          {"warnings", s.warnings}};
}

void write_json(const std::string& path, const json& j) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw std::runtime_error(path + ": cannot write");
    out << j.dump(2) << "\n";
    if (!out) throw std::runtime_error(path + ": cannot write");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    throw std::runtime_error(path + ": cannot rename " + tmp + " over it");
  }
}

std::vector<float> read_train_label_means(const std::string& summary_path, int cells) {
  std::ifstream in(summary_path);
  if (!in) throw InputError("--means-from " + summary_path + ": cannot open");
  json j;
  try {
    j = json::parse(in);
  } catch (const std::exception& e) {
    throw InputError("--means-from " + summary_path + ": not JSON: " + e.what());
  }
  if (!j.is_object() || !j.contains("train_label_means") || !j["train_label_means"].is_array()) {
    throw InputError("--means-from " + summary_path +
                     ": no train_label_means (not a bcnav-train summary.json)");
  }
  const json& a = j["train_label_means"];
  if (a.size() != static_cast<std::size_t>(cells)) {
    throw InputError("--means-from " + summary_path + ": " + std::to_string(a.size()) +
                     " training-label means, the cells have " + std::to_string(cells));
  }
  std::vector<float> means;
  for (const json& v : a) {
    if (!v.is_number()) {
      throw InputError("--means-from " + summary_path + ": a training-label mean is not a number");
    }
    means.push_back(v.get<float>());
  }
  return means;
}

}  // namespace bcnav::tools::train
