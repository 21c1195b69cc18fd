// How well a network predicts the labels of a set of samples, in the measures the experiment's
// results use (tools/analysis): all-cell MSE, front-cell MSE (cells within +-45 degrees, the
// policies' own selection), cell 0 MSE, the MSE of the per-cell-mean predictor, and how often
// the clearance policy's "blocked ahead" test decides the same on the prediction as on the
// labels. The per-cell means come from the caller: bcnav-train passes the training labels'.
#pragma once

#include <limits>
#include <span>
#include <string>
#include <vector>

#include "firmware_like/nn/model.hpp"
#include "tools/analysis/blocked_ahead.hpp"
#include "tools/train/sample_set.hpp"

namespace bcnav::tools::train {

struct PredictionMetrics {
  int frames = 0;
  double mse = std::numeric_limits<double>::quiet_NaN();        // mean over frames and cells
  double front_mse = std::numeric_limits<double>::quiet_NaN();  // over frames and front cells
  double cell0_mse = std::numeric_limits<double>::quiet_NaN();
  double mean_baseline_mse = std::numeric_limits<double>::quiet_NaN();  // the means predicted
  std::string blocked_rule;  // "clearance", or "" when the cells are not boundary cells
  analysis::BlockedAheadCounts blocked{};
  analysis::BlockedAheadRates blocked_rates{std::numeric_limits<double>::quiet_NaN(),
                                            std::numeric_limits<double>::quiet_NaN(),
                                            std::numeric_limits<double>::quiet_NaN()};
};

// The network's float outputs for samples `indices` of `set`: indices.size() x set.cells().
// Throws std::invalid_argument when the network's input or output size differs from the set's.
std::vector<float> predict(fw::nn::Model& model, const SampleSet& set,
                           std::span<const int> indices);

// The mean label of each cell over `indices` (set.cells() values; NaN with no samples).
std::vector<float> label_means(const SampleSet& set, std::span<const int> indices);

// The measures over `indices` from their predictions (as predict returns them); `means` is the
// constant predictor (set.cells() values; empty: mean_baseline_mse stays NaN). `cells` is the
// label kind's name ("b8", ...): it chooses the blocked-ahead rule (clearance for boundary cells).
PredictionMetrics score(const SampleSet& set, std::span<const int> indices,
                        std::span<const float> predictions, std::span<const float> means,
                        const std::string& cells);

}  // namespace bcnav::tools::train
