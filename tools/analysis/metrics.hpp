// Per-episode measurements of one run (a Track) in the world it ran in: how well the CNN
// predicted the laser-derived labels, and how the robot drove (contacts, distance, blocked
// time, coverage of the free floor). Every number is recomputed from the recorded samples;
// nothing is taken from the controller's own summaries (those are cross-checks only).
#pragma once

#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "firmware_like/cells/front_cells.hpp"
#include "sim_backend/world/world.hpp"
#include "tools/analysis/blocked_ahead.hpp"
#include "tools/analysis/track.hpp"

namespace bcnav::tools::analysis {

struct MetricsOptions {
  double grid_cell_m = 0.25;        // coverage grid pitch
  double blocked_speed_mps = 0.05;  // |forward_mps| below this counts as blocked
  double front_half_angle_deg = fw::cells::kFrontHalfAngleRad * 180.0 / std::numbers::pi;
  int spawn = 0;  // the flood fill of the reachable floor starts at this spawn
  // The driving policy's "blocked ahead" test for the blocked-ahead counts (kNone: not made).
  BlockedAheadRule blocked_ahead_rule = BlockedAheadRule::kNone;
};

// The world's free floor on a square grid: a cell is free when its centre is at least the
// robot radius from every wall, box side and cylinder (the robot disk fits there), and
// reachable when it connects to the spawn's cell through free cells (4-neighbour flood fill).
struct FloorGrid {
  double cell_m = 0.25;
  double x0_m = 0, y0_m = 0;  // centre of cell (0, 0)
  int nx = 0, ny = 0;
  double robot_radius_m = 0.25;
  std::vector<std::uint8_t> reachable;  // nx * ny, row-major (index = iy * nx + ix)
  int reachable_count = 0;
  double cx(int ix) const { return x0_m + ix * cell_m; }
  double cy(int iy) const { return y0_m + iy * cell_m; }
};
FloorGrid make_floor_grid(const sim::World& world, double cell_m = 0.25, int spawn = 0);

// Reachable cells whose centre came within the robot radius of the trajectory (the polyline of
// the poses), over grid.reachable_count. 0 when nothing is reachable.
struct Coverage {
  int visited = 0;
  int reachable = 0;
  double fraction = 0;
};
Coverage floor_coverage(const FloorGrid& grid, const std::vector<PoseSample>& poses);

// Cells within +-half_angle of straight ahead (cell t at t * 360 / d degrees), selected by the
// policies' own cells::is_front_cell (1e-9 rad tolerance): b8 -> {0, 1, 7}, b12 -> {0, 1, 11},
// b24 -> {0..3, 21..23}.
std::vector<int> front_cells(int d, double half_angle_deg = 45.0);

// Mean over the frame's `count` cells of (predicted - target)^2, recomputed from the arrays.
double frame_mse(const FrameSample& f);

// Sum of the distances between consecutive poses.
double path_length_m(const std::vector<PoseSample>& poses);

// Simulated seconds in which the robot was blocked: the interval from each pose to the next
// counts when |forward_mps| at its start is below `threshold` (turning in place or stopped).
// nav-eval's "blocked" is the policy's own front-blocked flag per tick, which a recording does
// not carry; this measured-speed definition is the recorded equivalent (the policies turn in
// place, at zero forward speed, exactly while blocked).
double blocked_seconds(const std::vector<PoseSample>& poses, double threshold_mps = 0.05);
// The same on the commanded speed (bcnav/drive linear_mps, stop flag counts as blocked).
double commanded_blocked_seconds(const std::vector<DriveSample>& drives,
                                 double threshold_mps = 0.05);

struct EpisodeMetrics {
  double duration_s = 0;
  // Prediction (frames with count > 0).
  int frames = 0;
  int cell_count = 0;
  double mse = 0;                    // mean over frames of frame_mse
  double stored_mse = 0;             // mean of the controller's own per-frame loss (cross-check)
  std::vector<double> per_cell_mse;  // cell_count entries, mean over frames
  std::vector<int> front;            // the front cells used
  double front_mse = 0;              // mean over frames and front cells
  // Added after the first results.json files (absent there: NaN, "" and 0 when read back).
  // Cell 0 (straight ahead) alone, mean over frames; NaN without frames.
  double cell0_mse = std::numeric_limits<double>::quiet_NaN();
  // The per-cell-mean predictor: each cell predicted by its mean target over the episode.
  // Its MSE is the mean over cells of each cell's target variance; a CNN that does not beat
  // it has learned nothing beyond the average label.
  double baseline_mean_mse = 0;
  // The driving policy's blocked-ahead decision on the targets (truth) and on the predictions,
  // per frame (blocked_ahead.hpp); rule "" and zero counts when the prediction drives nothing.
  std::string blocked_ahead_rule;
  BlockedAheadCounts blocked_ahead;
  BlockedAheadRates blocked_ahead_rates{std::numeric_limits<double>::quiet_NaN(),
                                        std::numeric_limits<double>::quiet_NaN(),
                                        std::numeric_limits<double>::quiet_NaN()};
  // Driving.
  int contacts = 0;  // CONTACT_BEGIN samples
  double distance_m = 0;
  double contacts_per_100m = 0;  // contacts / distance * 100; 0 contacts -> 0; distance 0 and
                                 // contacts > 0 -> +inf (results.json: "inf")
  int interventions = 0;
  double blocked_s = 0;            // blocked_seconds(poses)
  double blocked_fraction = 0;     // blocked_s / duration_s
  double commanded_blocked_s = 0;  // commanded_blocked_seconds(drives)
  Coverage coverage;
  bool collision_free = true;  // contacts == 0
};

// The world gives the coverage; everything else comes from the track.
EpisodeMetrics compute_episode_metrics(const Track& track, const sim::World& world,
                                       const MetricsOptions& options = {});
// The same with a floor grid already made (one grid per world serves all its episodes).
EpisodeMetrics compute_episode_metrics(const Track& track, const FloorGrid& grid,
                                       const MetricsOptions& options = {});

}  // namespace bcnav::tools::analysis
