// The JSON forms bcnav-train writes (summary.json, eval --json): metrics, per-recording sample
// counts, and the file writing itself. JSON has no NaN: a measure that could not be made (no
// frames, no blocked-ahead rule) is null. Reading back the training-label means of a summary
// is here too, so eval --means-from and the writer agree on the field.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tools/train/evaluation.hpp"
#include "tools/train/recording_samples.hpp"

namespace bcnav::tools::train {

// A finite number, or null.
nlohmann::json number_or_null(double v);

nlohmann::json to_json(const PredictionMetrics& m);
nlohmann::json to_json(const RecordingStats& s);

// Written next to `path` and renamed over it. Throws std::runtime_error naming the file.
void write_json(const std::string& path, const nlohmann::json& j);

// summary.json's "train_label_means" (cells values). Throws InputError naming the file when it
// cannot be read, is not a bcnav-train summary, or its means are not `cells` numbers.
std::vector<float> read_train_label_means(const std::string& summary_path, int cells);

}  // namespace bcnav::tools::train
