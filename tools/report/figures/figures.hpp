// The report's figures, one function (and one file) each. Each returns a finished picture; the
// report decides which runs go into which figure and where the PNG goes.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sim_backend/world/world.hpp"
#include "tools/analysis/manifest.hpp"
#include "tools/analysis/results.hpp"
#include "tools/analysis/track.hpp"
#include "tools/report/camera_frames.hpp"

namespace bcnav::tools::report::figures {

struct TrainingRun {
  const analysis::RunEntry* run;
  const analysis::Track* track;
};

// Figure 5: loss of every training sample over the training runs in order (faint), its moving
// average, the untrained network's loss when scored, lines where the world or cycle changes.
cv::Mat3b training_loss(const std::vector<TrainingRun>& runs, const std::string& title,
                        const std::vector<std::string>& train_worlds);

// Figure 6: predicted (top row) and target (bottom row) activation of the cells looking N/S/E/W
// along the trajectory.
cv::Mat3b allocentric(const sim::World& world, const analysis::Track& track,
                      const std::string& title);

// Figure 7: the trajectory coloured by each frame's mean squared error.
cv::Mat3b loss_map(const sim::World& world, const analysis::Track& track, const std::string& title);

// Figure 8: for grid cells `cells`, the true map over the floor, the labels and the
// predictions at the visited points.
cv::Mat3b grid_cells(const sim::World& world, const analysis::Track& track,
                     const std::vector<int>& cells, const std::string& title);

// Camera frames beside polar plots of their predicted and target cells.
cv::Mat3b camera_polar(const std::vector<CameraSnapshot>& snaps, const std::string& title);

// Per variant, from the analysis library's results (Results::variants): contacts per 100 m,
// MSE of all cells beside the front cells' MSE and the per-cell-mean baseline's, and the
// fraction of collision-free episodes (bar charts side by side, each bar labelled).
cv::Mat3b variant_bars(const std::vector<analysis::GroupResult>& variants,
                       const std::string& title);

}  // namespace bcnav::tools::report::figures
