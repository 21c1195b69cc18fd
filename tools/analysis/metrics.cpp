// Per-episode metrics: prediction errors recomputed from the recorded arrays, driving figures
// from the poses and contacts, coverage on a grid of the world's reachable free floor.
#include "tools/analysis/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <numbers>

#include "firmware_like/cells/front_cells.hpp"
#include "sim_backend/world/outline.hpp"

namespace bcnav::tools::analysis {

std::vector<int> front_cells(int d, double half_angle_deg) {
  std::vector<int> out;
  const double half_angle_rad = half_angle_deg * std::numbers::pi / 180.0;
  for (int t = 0; t < d; ++t) {
    if (fw::cells::is_front_cell(t, d, half_angle_rad)) out.push_back(t);
  }
  return out;
}

double frame_mse(const FrameSample& f) {
  if (f.count <= 0) return 0.0;
  double sum = 0.0;
  for (int i = 0; i < f.count; ++i) {
    const double e = static_cast<double>(f.predicted[static_cast<std::size_t>(i)]) -
                     static_cast<double>(f.target[static_cast<std::size_t>(i)]);
    sum += e * e;
  }
  return sum / f.count;
}

double path_length_m(const std::vector<PoseSample>& poses) {
  double sum = 0.0;
  for (std::size_t i = 1; i < poses.size(); ++i) {
    sum += std::hypot(poses[i].x_m - poses[i - 1].x_m, poses[i].y_m - poses[i - 1].y_m);
  }
  return sum;
}

double blocked_seconds(const std::vector<PoseSample>& poses, double threshold_mps) {
  double sum = 0.0;
  for (std::size_t i = 1; i < poses.size(); ++i) {
    if (std::abs(poses[i - 1].forward_mps) < threshold_mps) sum += poses[i].t_s - poses[i - 1].t_s;
  }
  return sum;
}

double commanded_blocked_seconds(const std::vector<DriveSample>& drives, double threshold_mps) {
  double sum = 0.0;
  for (std::size_t i = 1; i < drives.size(); ++i) {
    const DriveSample& d = drives[i - 1];
    if (d.stop || std::abs(d.linear_mps) < threshold_mps) sum += drives[i].t_s - d.t_s;
  }
  return sum;
}

FloorGrid make_floor_grid(const sim::World& world, double cell_m, int spawn) {
  FloorGrid g;
  g.cell_m = cell_m;
  g.robot_radius_m = world.robot_radius;
  const Eigen::Vector4d b = world.bounds();
  g.x0_m = b[0] + cell_m / 2.0;
  g.y0_m = b[1] + cell_m / 2.0;
  g.nx = std::max(1, static_cast<int>(std::ceil((b[2] - b[0]) / cell_m)));
  g.ny = std::max(1, static_cast<int>(std::ceil((b[3] - b[1]) / cell_m)));
  const std::size_t n = static_cast<std::size_t>(g.nx) * static_cast<std::size_t>(g.ny);
  // The same proximity query the contact model uses, so "free" means the robot disk fits.
  const sim::Outline outline = sim::make_outline(world);
  std::vector<std::uint8_t> free(n, 0);
  for (int iy = 0; iy < g.ny; ++iy) {
    for (int ix = 0; ix < g.nx; ++ix) {
      bool clear = true;
      sim::for_each_within(outline, Eigen::Vector2d(g.cx(ix), g.cy(iy)), world.robot_radius,
                           [&](const sim::Proximity&) { clear = false; });
      free[static_cast<std::size_t>(iy * g.nx + ix)] = clear ? 1 : 0;
    }
  }
  g.reachable.assign(n, 0);
  if (world.spawns.empty() || spawn < 0 || static_cast<std::size_t>(spawn) >= world.spawns.size()) {
    return g;
  }
  // Start at the free cell nearest the spawn: the spawn itself was checked against the robot
  // radius, but the nearest cell centre may lie closer to a wall.
  const sim::Pose2& s = world.spawns[static_cast<std::size_t>(spawn)];
  int start = -1;
  double best = std::numeric_limits<double>::infinity();
  for (int iy = 0; iy < g.ny; ++iy) {
    for (int ix = 0; ix < g.nx; ++ix) {
      if (!free[static_cast<std::size_t>(iy * g.nx + ix)]) continue;
      const double d = std::hypot(g.cx(ix) - s.x, g.cy(iy) - s.y);
      if (d < best) {
        best = d;
        start = iy * g.nx + ix;
      }
    }
  }
  if (start < 0 || best > 2.0 * cell_m) return g;  // no free cell near the spawn
  std::deque<int> queue{start};
  g.reachable[static_cast<std::size_t>(start)] = 1;
  while (!queue.empty()) {
    const int c = queue.front();
    queue.pop_front();
    ++g.reachable_count;
    const int ix = c % g.nx, iy = c / g.nx;
    const int nbr[4][2] = {{ix + 1, iy}, {ix - 1, iy}, {ix, iy + 1}, {ix, iy - 1}};
    for (const auto& q : nbr) {
      if (q[0] < 0 || q[1] < 0 || q[0] >= g.nx || q[1] >= g.ny) continue;
      const std::size_t k = static_cast<std::size_t>(q[1] * g.nx + q[0]);
      if (free[k] && !g.reachable[k]) {
        g.reachable[k] = 1;
        queue.push_back(static_cast<int>(k));
      }
    }
  }
  return g;
}

Coverage floor_coverage(const FloorGrid& grid, const std::vector<PoseSample>& poses) {
  Coverage cov;
  cov.reachable = grid.reachable_count;
  if (poses.empty() || grid.reachable_count == 0) return cov;
  std::vector<std::uint8_t> seen(grid.reachable.size(), 0);
  const double r = grid.robot_radius_m;
  // Each step of the trajectory is a segment; mark the cells whose centre is within r of it.
  auto mark_segment = [&](double ax, double ay, double bx, double by) {
    const int ix0 =
        std::max(0, static_cast<int>(std::floor((std::min(ax, bx) - r - grid.x0_m) / grid.cell_m)));
    const int ix1 = std::min(
        grid.nx - 1, static_cast<int>(std::ceil((std::max(ax, bx) + r - grid.x0_m) / grid.cell_m)));
    const int iy0 =
        std::max(0, static_cast<int>(std::floor((std::min(ay, by) - r - grid.y0_m) / grid.cell_m)));
    const int iy1 = std::min(
        grid.ny - 1, static_cast<int>(std::ceil((std::max(ay, by) + r - grid.y0_m) / grid.cell_m)));
    const double dx = bx - ax, dy = by - ay;
    const double len2 = dx * dx + dy * dy;
    for (int iy = iy0; iy <= iy1; ++iy) {
      for (int ix = ix0; ix <= ix1; ++ix) {
        const std::size_t k = static_cast<std::size_t>(iy * grid.nx + ix);
        if (!grid.reachable[k] || seen[k]) continue;
        const double px = grid.cx(ix) - ax, py = grid.cy(iy) - ay;
        const double t = len2 > 0 ? std::clamp((px * dx + py * dy) / len2, 0.0, 1.0) : 0.0;
        if (std::hypot(px - t * dx, py - t * dy) <= r) seen[k] = 1;
      }
    }
  };
  if (poses.size() == 1) mark_segment(poses[0].x_m, poses[0].y_m, poses[0].x_m, poses[0].y_m);
  for (std::size_t i = 1; i < poses.size(); ++i) {
    mark_segment(poses[i - 1].x_m, poses[i - 1].y_m, poses[i].x_m, poses[i].y_m);
  }
  cov.visited = static_cast<int>(std::count(seen.begin(), seen.end(), std::uint8_t{1}));
  cov.fraction = static_cast<double>(cov.visited) / cov.reachable;
  return cov;
}

EpisodeMetrics compute_episode_metrics(const Track& track, const sim::World& world,
                                       const MetricsOptions& options) {
  return compute_episode_metrics(track, make_floor_grid(world, options.grid_cell_m, options.spawn),
                                 options);
}

EpisodeMetrics compute_episode_metrics(const Track& track, const FloorGrid& grid,
                                       const MetricsOptions& options) {
  EpisodeMetrics m;
  m.duration_s = track.duration_s;

  // Prediction. The cell count is the largest a frame used (all frames of a run use the same).
  int d = track.cell_count;
  for (const FrameSample& f : track.frames) d = std::max(d, f.count);
  d = std::min(d, kMaxCells);
  m.cell_count = d;
  m.front = front_cells(d, options.front_half_angle_deg);
  std::vector<double> err2(static_cast<std::size_t>(d), 0.0),
      tsum(static_cast<std::size_t>(d), 0.0), tsum2(static_cast<std::size_t>(d), 0.0);
  std::vector<int> n_cell(static_cast<std::size_t>(d), 0);
  double mse_sum = 0.0, stored_sum = 0.0, front_sum = 0.0;
  int front_n = 0;
  for (const FrameSample& f : track.frames) {
    if (f.count <= 0) continue;
    ++m.frames;
    mse_sum += frame_mse(f);
    stored_sum += f.loss;
    for (int i = 0; i < std::min(f.count, d); ++i) {
      const auto k = static_cast<std::size_t>(i);
      const double t = f.target[k];
      const double e = static_cast<double>(f.predicted[k]) - t;
      err2[k] += e * e;
      tsum[k] += t;
      tsum2[k] += t * t;
      ++n_cell[k];
    }
    for (int i : m.front) {
      if (i >= f.count) continue;
      const auto k = static_cast<std::size_t>(i);
      const double e = static_cast<double>(f.predicted[k]) - static_cast<double>(f.target[k]);
      front_sum += e * e;
      ++front_n;
    }
  }
  if (m.frames > 0) {
    m.mse = mse_sum / m.frames;
    m.stored_mse = stored_sum / m.frames;
  }
  m.front_mse = front_n > 0 ? front_sum / front_n : 0.0;
  if (d > 0 && n_cell[0] > 0) m.cell0_mse = err2[0] / n_cell[0];
  m.blocked_ahead_rule = blocked_ahead_rule_name(options.blocked_ahead_rule);
  m.blocked_ahead = count_blocked_ahead(options.blocked_ahead_rule, track.frames);
  m.blocked_ahead_rates = blocked_ahead_rates(m.blocked_ahead);
  m.per_cell_mse.assign(static_cast<std::size_t>(d), 0.0);
  double base_sum = 0.0;
  int base_cells = 0;
  for (std::size_t k = 0; k < static_cast<std::size_t>(d); ++k) {
    if (n_cell[k] == 0) continue;
    const double n = n_cell[k];
    m.per_cell_mse[k] = err2[k] / n;
    // Predicting the mean: the error is the (population) variance of the cell's target.
    const double mean = tsum[k] / n;
    base_sum += std::max(0.0, tsum2[k] / n - mean * mean);
    ++base_cells;
  }
  m.baseline_mean_mse = base_cells > 0 ? base_sum / base_cells : 0.0;

  // Driving.
  m.contacts = static_cast<int>(track.contacts.size());
  m.collision_free = m.contacts == 0;
  m.distance_m = path_length_m(track.poses);
  if (m.contacts == 0) {
    m.contacts_per_100m = 0.0;
  } else {
    m.contacts_per_100m = m.distance_m > 0 ? 100.0 * m.contacts / m.distance_m
                                           : std::numeric_limits<double>::infinity();
  }
  m.interventions = track.interventions;
  m.blocked_s = blocked_seconds(track.poses, options.blocked_speed_mps);
  m.blocked_fraction = m.duration_s > 0 ? m.blocked_s / m.duration_s : 0.0;
  m.commanded_blocked_s = commanded_blocked_seconds(track.drives, options.blocked_speed_mps);
  m.coverage = floor_coverage(grid, track.poses);
  return m;
}

}  // namespace bcnav::tools::analysis
