// curve.png of a bcnav-train run: the training loss and the validation front-cell MSE per
// epoch on one pair of axes (both are MSEs of sigmoid outputs against labels in [0, 1]), with
// the per-cell-mean predictor's validation MSE as a reference line a network must get under.
#pragma once

#include <string>
#include <vector>

namespace bcnav::tools::train {

struct CurvePoint {
  int epoch = 0;
  double train_loss = 0;
  double val_front_mse = 0;  // NaN without validation
};

// Writes the PNG; `baseline_front_mse` NaN draws no reference line. Throws std::runtime_error
// naming the path when it cannot be written.
void write_learning_curve(const std::string& path, const std::vector<CurvePoint>& points,
                          double baseline_front_mse, const std::string& title);

}  // namespace bcnav::tools::train
