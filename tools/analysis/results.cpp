// compute_results: every run of the manifest read back (tracks, metrics), aggregated per
// (variant, seed, world) and per variant, checked against the targets and the paper's
// claims. Verdicts are computed from the measured numbers only. results.json is written and
// read in results_json.cpp, results.md and the terminal table in results_tables.cpp.
#include "tools/analysis/results.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>
#include <tuple>

#include "sim_backend/world/world_loader.hpp"
#include "tools/analysis/number_text.hpp"

namespace bcnav::tools::analysis {
namespace {

namespace fs = std::filesystem;

// Issue targets for the boundary variants that should navigate (b8, b12, b24).
constexpr double kMaxContactsPer100m = 1.0;
constexpr double kMinCollisionFree = 0.9;
constexpr double kMinCoverageVsLaser = 0.6;  // coverage at least 60% of the laser's
constexpr double kMaxBlockedVsLaser = 0.15;  // blocked at most the laser's + 15 points
constexpr double kMaxCell0Mse = 0.015;
constexpr double kMinBlockedAheadRight = 0.95;
constexpr double kMaxFrontMse = 0.05;
// The upper-bound baseline the CNN variants' coverage and blocked time are compared with.
constexpr const char* kLaserVariant = "laser";
// Paper: training loss settles at 0.02-0.05.
constexpr double kPaperLossLo = 0.02, kPaperLossHi = 0.05;
// "Grid cells not predictable": the CNN does not beat the per-cell-mean predictor by more
// than this fraction of the baseline's MSE.
constexpr double kGridMargin = 0.05;

std::string join_path(const std::string& dir, const std::string& file) {
  if (file.empty()) return file;
  const fs::path p(file);
  return p.is_absolute() ? file : (fs::path(dir) / p).string();
}

// Worlds are loaded once; the floor grid (coverage) is made once per world.
class WorldCache {
 public:
  explicit WorldCache(std::string dir) : dir_(std::move(dir)) {}
  const FloorGrid& grid(const RunEntry& run) {
    const std::string key = run.world_path.empty() ? run.world : run.world_path;
    auto it = grids_.find(key);
    if (it != grids_.end()) return it->second;
    sim::World w;
    // A world given as a file may be relative to the experiment folder rather than the cwd.
    const std::string rel = join_path(dir_, key);
    if (!key.empty() && fs::exists(rel) && !fs::exists(key)) {
      w = sim::load_world(rel);
    } else {
      w = sim::load_world(key);
    }
    // Coverage is of the floor reachable from spawn 0, the same for every episode of a world.
    return grids_.emplace(key, make_floor_grid(w, 0.25, 0)).first->second;
  }

 private:
  std::string dir_;
  std::map<std::string, FloorGrid> grids_;
};

GroupResult aggregate(const std::vector<const EpisodeResult*>& eps, const std::string& variant,
                      std::uint64_t seed, const std::string& world) {
  GroupResult g;
  g.variant = variant;
  g.seed = seed;
  g.world = world;
  double mse = 0, front = 0, base = 0, cov = 0, cell0 = 0;
  int front_frames = 0, cell0_frames = 0;
  for (const EpisodeResult* e : eps) {
    const EpisodeMetrics& m = e->metrics;
    ++g.episodes;
    g.collision_free += m.collision_free ? 1 : 0;
    g.frames += m.frames;
    mse += m.mse * m.frames;
    base += m.baseline_mean_mse * m.frames;
    if (!m.front.empty()) {
      front += m.front_mse * m.frames;
      front_frames += m.frames;
    }
    if (std::isfinite(m.cell0_mse)) {
      cell0 += m.cell0_mse * m.frames;
      cell0_frames += m.frames;
    }
    if (!m.blocked_ahead_rule.empty()) {
      if (g.blocked_ahead_rule.empty()) g.blocked_ahead_rule = m.blocked_ahead_rule;
      if (g.blocked_ahead_rule != m.blocked_ahead_rule) g.blocked_ahead_rule = "mixed";
    }
    add_counts(g.blocked_ahead, m.blocked_ahead);
    if (g.per_cell_mse.size() < m.per_cell_mse.size()) g.per_cell_mse.resize(m.per_cell_mse.size());
    for (std::size_t k = 0; k < m.per_cell_mse.size(); ++k)
      g.per_cell_mse[k] += m.per_cell_mse[k] * m.frames;
    g.contacts += m.contacts;
    g.distance_m += m.distance_m;
    g.interventions += m.interventions;
    g.duration_s += m.duration_s;
    g.blocked_s += m.blocked_s;
    cov += m.coverage.fraction;
  }
  if (g.frames > 0) {
    g.mse = mse / g.frames;
    g.baseline_mean_mse = base / g.frames;
    for (double& c : g.per_cell_mse) c /= g.frames;
  }
  if (front_frames > 0) g.front_mse = front / front_frames;
  if (cell0_frames > 0) g.cell0_mse = cell0 / cell0_frames;
  g.blocked_ahead_rates = blocked_ahead_rates(g.blocked_ahead);
  if (g.episodes > 0) {
    g.collision_free_fraction = static_cast<double>(g.collision_free) / g.episodes;
    g.coverage = cov / g.episodes;
  }
  g.contacts_per_100m = g.contacts == 0    ? 0.0
                        : g.distance_m > 0 ? 100.0 * g.contacts / g.distance_m
                                           : std::numeric_limits<double>::infinity();
  g.blocked_fraction = g.duration_s > 0 ? g.blocked_s / g.duration_s : 0.0;
  return g;
}

// The laser baseline's episodes by (seed, world, episode index): the same spawn and simulation
// seed as the CNN variants' episode of that key.
using EpisodeKey = std::tuple<std::uint64_t, std::string, int>;
using LaserEpisodes = std::map<EpisodeKey, const EpisodeResult*>;

LaserEpisodes laser_episodes(const std::vector<EpisodeResult>& episodes) {
  LaserEpisodes out;
  for (const EpisodeResult& e : episodes) {
    if (e.variant == kLaserVariant) out.emplace(EpisodeKey{e.seed, e.world, e.episode}, &e);
  }
  return out;
}

// Coverage and blocked time of the group against the laser in the same episodes; only the
// group's episodes with a laser counterpart count.
void compare_with_laser(GroupResult& g, const std::vector<const EpisodeResult*>& eps,
                        const LaserEpisodes& laser) {
  double cov = 0, laser_cov = 0, blocked = 0, duration = 0, laser_blocked = 0, laser_duration = 0;
  int n = 0;
  for (const EpisodeResult* e : eps) {
    const auto it = laser.find(EpisodeKey{e->seed, e->world, e->episode});
    if (it == laser.end()) continue;
    const EpisodeMetrics& l = it->second->metrics;
    ++n;
    cov += e->metrics.coverage.fraction;
    laser_cov += l.coverage.fraction;
    blocked += e->metrics.blocked_s;
    duration += e->metrics.duration_s;
    laser_blocked += l.blocked_s;
    laser_duration += l.duration_s;
  }
  g.laser_episodes = n;
  if (n == 0) return;
  g.laser_coverage = laser_cov / n;
  if (laser_cov > 0) g.coverage_vs_laser = cov / laser_cov;
  if (laser_duration > 0) g.laser_blocked_fraction = laser_blocked / laser_duration;
  if (duration > 0 && laser_duration > 0)
    g.blocked_vs_laser = blocked / duration - g.laser_blocked_fraction;
}

struct TrainRun {
  const RunEntry* run;
  Track track;
};

TrainingResult summarize_training(const std::vector<const TrainRun*>& runs,
                                  const std::string& variant, std::uint64_t seed, int cycle) {
  TrainingResult t;
  t.variant = variant;
  t.seed = seed;
  t.cycle = cycle;
  std::vector<double> losses;
  for (const TrainRun* r : runs) {
    ++t.runs;
    for (const TrainSample& s : r->track.training) losses.push_back(s.loss);
    t.interventions += r->track.interventions;
    t.contacts += static_cast<int>(r->track.contacts.size());
    t.distance_m += path_length_m(r->track.poses);
  }
  t.samples = losses.size();
  if (!losses.empty()) {
    const std::size_t tenth = std::max<std::size_t>(1, losses.size() / 10);
    double all = 0, first = 0, last = 0;
    for (double l : losses) all += l;
    for (std::size_t i = 0; i < tenth; ++i) {
      first += losses[i];
      last += losses[losses.size() - 1 - i];
    }
    t.mean_loss = all / static_cast<double>(losses.size());
    t.first10_loss = first / static_cast<double>(tenth);
    t.last10_loss = last / static_cast<double>(tenth);
  }
  return t;
}

const GroupResult* find_variant(const Results& r, const std::string& v) {
  for (const GroupResult& g : r.variants) {
    if (g.variant == v && g.episodes > 0) return &g;
  }
  return nullptr;
}

bool navigates(const GroupResult& g) {
  return g.contacts_per_100m <= kMaxContactsPer100m &&
         g.collision_free_fraction >= kMinCollisionFree;
}

std::string nav_evidence(const GroupResult& g) {
  return g.variant + ": " + fmt(g.contacts_per_100m, 2) + " contacts/100 m (" +
         std::to_string(g.contacts) + " in " + fmt(g.distance_m, 1) + " m), " +
         std::to_string(g.collision_free) + "/" + std::to_string(g.episodes) +
         " episodes collision-free, blocked " + fmt(100 * g.blocked_fraction, 0) +
         "% of the time, " + fmt(100 * g.coverage, 1) + "% of the floor covered";
}

// The targets per boundary variant. A value that is not measured (NaN: no frames, no
// laser episodes to compare with) is not evaluated, never passed.
void add_targets(Results& r) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  for (const char* v : {"b8", "b12", "b24"}) {
    const GroupResult* g = find_variant(r, v);
    const bool frames = g != nullptr && g->frames > 0;
    auto add = [&](const char* metric, const std::string& target, double measured, auto pass) {
      TargetCheck t;
      t.variant = v;
      t.metric = metric;
      t.target = target;
      t.evaluated = g != nullptr && !std::isnan(measured);
      t.measured = t.evaluated ? measured : kNaN;
      t.pass = t.evaluated && pass(measured);
      r.targets.push_back(t);
    };
    add("contacts_per_100m", "<= 1", g ? g->contacts_per_100m : kNaN,
        [](double x) { return x <= kMaxContactsPer100m; });
    add("collision_free_fraction", ">= 0.90", g ? g->collision_free_fraction : kNaN,
        [](double x) { return x >= kMinCollisionFree; });
    add("coverage_vs_laser", ">= 0.60 (of the laser's)", g ? g->coverage_vs_laser : kNaN,
        [](double x) { return x >= kMinCoverageVsLaser; });
    add("blocked_vs_laser", "<= +0.15 (laser + 15 points)", g ? g->blocked_vs_laser : kNaN,
        [](double x) { return x <= kMaxBlockedVsLaser; });
    add("cell0_mse", "<= 0.015", frames ? g->cell0_mse : kNaN,
        [](double x) { return x <= kMaxCell0Mse; });
    add("blocked_ahead_right", ">= 0.95", g ? g->blocked_ahead_rates.right : kNaN,
        [](double x) { return x >= kMinBlockedAheadRight; });
    add("front_mse", "<= 0.05", frames ? g->front_mse : kNaN,
        [](double x) { return x <= kMaxFrontMse; });
    // Below the per-cell-mean predictor on the same frames (its MSE is in the target's text).
    const double base = frames ? g->baseline_mean_mse : kNaN;
    add("mse", "< per-cell-mean MSE " + (frames ? fmt(base, 4) : std::string("-")),
        frames ? g->mse : kNaN, [base](double x) { return x < base; });
  }
}

void add_claims(Results& r) {
  const GroupResult* b8 = find_variant(r, "b8");
  const GroupResult* b12 = find_variant(r, "b12");
  const GroupResult* b24 = find_variant(r, "b24");
  const GroupResult* g24 = find_variant(r, "g24");
  {
    ClaimCheck c;
    c.claim = "d = 8 and d = 12 boundary cells navigate the novel test environments";
    std::string ev;
    bool all = true;
    int n = 0;
    for (const GroupResult* g : {b8, b12}) {
      if (!g) continue;
      ++n;
      if (!ev.empty()) ev += "; ";
      ev += nav_evidence(*g);
      all = all && navigates(*g);
    }
    if (!b8) ev += (ev.empty() ? "" : "; ") + std::string("b8 not tested");
    if (!b12) ev += (ev.empty() ? "" : "; ") + std::string("b12 not tested");
    ev += " (navigates: <= 1 contact/100 m and >= 90% episodes collision-free)";
    c.evidence = ev;
    c.verdict = n == 0 ? "not tested"
                       : (all && n == 2 ? "reproduced"
                          : all         ? "partly tested, reproduced where tested"
                                        : "not reproduced");
    r.claims.push_back(c);
  }
  {
    ClaimCheck c;
    c.claim = "d = 24 boundary cells fail to navigate";
    if (!b24 || (!b8 && !b12)) {
      c.evidence = !b24 ? "b24 not tested" : "neither b8 nor b12 tested";
      c.verdict = "not tested";
    } else {
      // The claim is a contrast: the smaller cell sets navigate and d = 24 does not. When
      // none of them navigates, b24 failing shows nothing about d.
      std::string ev = nav_evidence(*b24);
      bool small_navigates = false;
      for (const GroupResult* g : {b8, b12}) {
        if (!g) continue;
        small_navigates = small_navigates || navigates(*g);
        ev += "; vs " + nav_evidence(*g);
      }
      c.evidence = ev + " (fails: misses a navigation target that b8 or b12 meets)";
      c.verdict = navigates(*b24)   ? "not reproduced"
                  : small_navigates ? "reproduced"
                                    : "inconclusive: b24 fails, but so do b8 and b12";
    }
    r.claims.push_back(c);
  }
  {
    ClaimCheck c;
    c.claim = "training loss settles at 0.02-0.05";
    std::string ev;
    int n = 0;
    bool all_in = true;
    for (const TrainingResult& t : r.training) {
      if (t.cycle != 0 || t.samples == 0) continue;
      if (t.variant != "b8" && t.variant != "b12" && t.variant != "b24") continue;
      ++n;
      const bool in = t.last10_loss >= kPaperLossLo && t.last10_loss <= kPaperLossHi;
      all_in = all_in && in;
      if (!ev.empty()) ev += "; ";
      ev += t.variant + " seed " + std::to_string(t.seed) + ": last 10% " + fmt(t.last10_loss, 4) +
            " (first 10% " + fmt(t.first10_loss, 4) + ", " + std::to_string(t.samples) +
            " samples)";
    }
    c.evidence = n == 0 ? "no training rows of a boundary variant" : ev;
    c.verdict = n == 0 ? "not tested" : all_in ? "reproduced" : "not reproduced";
    r.claims.push_back(c);
  }
  {
    ClaimCheck c;
    c.claim = "grid cells cannot be predicted from images";
    if (!g24 || g24->frames == 0) {
      c.evidence = "g24 not tested";
      c.verdict = "not tested";
    } else {
      c.evidence = "g24 test MSE " + fmt(g24->mse, 4) + " vs per-cell-mean predictor " +
                   fmt(g24->baseline_mean_mse, 4) + " over " + std::to_string(g24->frames) +
                   " frames (not predictable: the CNN does not beat the mean predictor by more "
                   "than 5%)";
      c.verdict = g24->mse >= (1.0 - kGridMargin) * g24->baseline_mean_mse ? "reproduced"
                                                                           : "not reproduced";
    }
    r.claims.push_back(c);
  }
}

}  // namespace

Results compute_results(const Manifest& m, const std::string& experiment_dir) {
  Results r;
  r.protocol = m.protocol;
  r.started_utc = m.started_utc;
  r.bcnav_version = m.bcnav_version;
  r.bcnav_revision = m.bcnav_revision;
  r.runs_total = static_cast<int>(m.runs.size());
  WorldCache worlds(experiment_dir);
  std::vector<std::unique_ptr<TrainRun>> train;
  for (const RunEntry& run : m.runs) {
    if (run.status != "done") {
      r.skipped.push_back({run.id, run.status, run.error});
      continue;
    }
    try {
      if (run.recording.empty())
        throw std::runtime_error("run " + run.id + ": no recording in the manifest");
      Track track = load_track(join_path(experiment_dir, run.recording),
                               join_path(experiment_dir, run.event_log));
      if (run.phase == "test") {
        EpisodeResult e;
        e.run_id = run.id;
        e.variant = run.variant;
        e.seed = run.seed;
        e.world = run.world;
        e.episode = run.episode;
        // The policy the CNN drove with decides "blocked ahead" (the run's, else the
        // experiment's); the cells are those the recording says the controller predicted.
        MetricsOptions options;
        options.blocked_ahead_rule =
            blocked_ahead_rule(run.policy.empty() ? m.policy : run.policy,
                               track.cells.empty() ? run.cells : track.cells);
        e.metrics = compute_episode_metrics(track, worlds.grid(run), options);
        e.damage = track.damage;
        r.episodes.push_back(std::move(e));
      } else {
        auto t = std::make_unique<TrainRun>();
        t->run = &run;
        t->track = std::move(track);
        train.push_back(std::move(t));
      }
      ++r.runs_used;
    } catch (const std::exception& e) {
      r.skipped.push_back({run.id, "unreadable", e.what()});
    }
  }

  // Groups in the order their first episode appears in the manifest.
  const LaserEpisodes laser = laser_episodes(r.episodes);
  std::vector<std::tuple<std::string, std::uint64_t, std::string>> keys;
  std::vector<std::string> variants;
  for (const EpisodeResult& e : r.episodes) {
    auto k = std::make_tuple(e.variant, e.seed, e.world);
    if (std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
    if (std::find(variants.begin(), variants.end(), e.variant) == variants.end())
      variants.push_back(e.variant);
  }
  for (const auto& [v, s, w] : keys) {
    std::vector<const EpisodeResult*> eps;
    for (const EpisodeResult& e : r.episodes) {
      if (e.variant == v && e.seed == s && e.world == w) eps.push_back(&e);
    }
    r.groups.push_back(aggregate(eps, v, s, w));
    compare_with_laser(r.groups.back(), eps, laser);
  }
  for (const std::string& v : variants) {
    std::vector<const EpisodeResult*> eps;
    for (const EpisodeResult& e : r.episodes) {
      if (e.variant == v) eps.push_back(&e);
    }
    r.variants.push_back(aggregate(eps, v, 0, "all"));
    compare_with_laser(r.variants.back(), eps, laser);
  }

  // Training per (variant, seed, cycle) and per (variant, seed) over all cycles (cycle 0).
  std::vector<std::pair<std::string, std::uint64_t>> vs;
  for (const auto& t : train) {
    auto k = std::make_pair(t->run->variant, t->run->seed);
    if (std::find(vs.begin(), vs.end(), k) == vs.end()) vs.push_back(k);
  }
  for (const auto& [v, s] : vs) {
    std::vector<int> cycles;
    std::vector<const TrainRun*> all;
    for (const auto& t : train) {
      if (t->run->variant != v || t->run->seed != s) continue;
      all.push_back(t.get());
      if (std::find(cycles.begin(), cycles.end(), t->run->cycle) == cycles.end())
        cycles.push_back(t->run->cycle);
    }
    std::sort(cycles.begin(), cycles.end());
    for (int c : cycles) {
      std::vector<const TrainRun*> in;
      for (const TrainRun* t : all) {
        if (t->run->cycle == c) in.push_back(t);
      }
      r.training.push_back(summarize_training(in, v, s, c));
    }
    r.training.push_back(summarize_training(all, v, s, 0));
  }

  add_targets(r);
  add_claims(r);
  r.notes = {
      "MSE: mean over frames of the per-frame mean over cells of (predicted - target)^2, "
      "recomputed from the recorded bcnav/activations arrays; groups weight episodes by frames.",
      "Front MSE: cells within +-45 degrees of straight ahead (b8: 7,0,1; b12: 11,0,1; b24: "
      "21-23,0-3). Cell 0 MSE: the cell looking straight ahead alone.",
      "Mean baseline: predicting each cell's mean target over the episode (its variance).",
      "Blocked ahead: the driving policy's test, per camera frame, on the laser's targets (the "
      "truth) and on the predictions - " +
          blocked_ahead_rule_text(BlockedAheadRule::kClearance) + "; " +
          blocked_ahead_rule_text(BlockedAheadRule::kPaper) +
          " (without the clearance policy's smoothing and hysteresis). Right: the fraction of "
          "frames decided the same; false-open: of the truly blocked frames, the fraction "
          "predicted open (the dangerous error); false-blocked: of the truly open frames, the "
          "fraction predicted blocked. Only for CNN-driven boundary variants.",
      "Against the laser: in the test episodes the laser baseline also ran (same seed, world "
      "and episode), coverage / the laser's coverage, and blocked fraction minus the laser's "
      "(percentage points).",
      "Contacts: bcnav/contact samples with phase CONTACT_BEGIN; collision-free: 0 contacts.",
      "Distance: sum of displacements between consecutive bcnav/pose samples.",
      "Blocked: simulated seconds with |forward speed| < 0.05 m/s (turning in place or stopped).",
      "Coverage: fraction of the reachable free floor (0.25 m grid; cell centre >= robot radius "
      "from every obstacle, flood-filled from spawn 0) whose centre came within the robot radius "
      "of the trajectory.",
      "Training: first/last 10% of the training rows (loss before each update) in run order.",
      "Variants 'laser' (laser policy, upper bound) and 'blind' (ignores perception, lower "
      "bound) are measured like the CNN variants; their MSE is of whatever the CNN predicted "
      "alongside, if anything."};
  return r;
}

}  // namespace bcnav::tools::analysis
