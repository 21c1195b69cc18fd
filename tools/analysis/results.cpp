// compute_results: every run of the manifest read back (tracks, metrics), aggregated per
// (variant, seed, world) and per variant, checked against the targets and the paper's
// claims; write_results / format_results_table present them, read_results reads results.json
// back. Verdicts are computed from the measured numbers only.
#include "analysis/results.hpp"

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <tuple>
#include <type_traits>

#include "analysis/json_file.hpp"
#include "world/world_loader.hpp"

namespace bcnav::tools::analysis {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Issue targets for the boundary variants that should navigate (b8, b12, b24).
constexpr double kMaxContactsPer100m = 1.0;
constexpr double kMinCollisionFree = 0.9;
constexpr double kMinCoverageVsLaser = 0.6;   // coverage at least 60% of the laser's
constexpr double kMaxBlockedVsLaser = 0.15;   // blocked at most the laser's + 15 points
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

std::string fmt(double v, int prec = 3) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "nan";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", prec, v);
  return buf;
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
    for (std::size_t k = 0; k < m.per_cell_mse.size(); ++k) g.per_cell_mse[k] += m.per_cell_mse[k] * m.frames;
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
  g.contacts_per_100m = g.contacts == 0 ? 0.0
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
  if (duration > 0 && laser_duration > 0) g.blocked_vs_laser = blocked / duration - g.laser_blocked_fraction;
}

struct TrainRun {
  const RunEntry* run;
  Track track;
};

TrainingResult summarize_training(const std::vector<const TrainRun*>& runs, const std::string& variant,
                                  std::uint64_t seed, int cycle) {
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
  return g.contacts_per_100m <= kMaxContactsPer100m && g.collision_free_fraction >= kMinCollisionFree;
}

std::string nav_evidence(const GroupResult& g) {
  return g.variant + ": " + fmt(g.contacts_per_100m, 2) + " contacts/100 m (" +
         std::to_string(g.contacts) + " in " + fmt(g.distance_m, 1) + " m), " +
         std::to_string(g.collision_free) + "/" + std::to_string(g.episodes) +
         " episodes collision-free, blocked " + fmt(100 * g.blocked_fraction, 0) + "% of the time, " +
         fmt(100 * g.coverage, 1) + "% of the floor covered";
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
    c.verdict = n == 0 ? "not tested" : (all && n == 2 ? "reproduced" : all ? "partly tested, reproduced where tested" : "not reproduced");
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
      c.verdict = navigates(*b24)     ? "not reproduced"
                  : small_navigates   ? "reproduced"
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
            " (first 10% " + fmt(t.first10_loss, 4) + ", " + std::to_string(t.samples) + " samples)";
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
      c.verdict = g24->mse >= (1.0 - kGridMargin) * g24->baseline_mean_mse ? "reproduced" : "not reproduced";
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
      if (run.recording.empty()) throw std::runtime_error("run " + run.id + ": no recording in the manifest");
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
        options.blocked_ahead_rule = blocked_ahead_rule(run.policy.empty() ? m.policy : run.policy,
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
    if (std::find(variants.begin(), variants.end(), e.variant) == variants.end()) variants.push_back(e.variant);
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
      if (std::find(cycles.begin(), cycles.end(), t->run->cycle) == cycles.end()) cycles.push_back(t->run->cycle);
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

// results.json. nlohmann's macros convert a double with its own rule, which cannot read back
// the null it writes for NaN and infinity; so the structs with doubles list their members once
// in a fields() function that the writer and the reader share, every double going through
// encode/decode below, and so does Results, so that an error says which group or episode it is
// in. The structs of strings only use the macros.

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// A value of results.json that cannot be read, and where it is, e.g. "groups[1].mse".
class FieldError : public std::runtime_error {
 public:
  FieldError(const std::string& where, const std::string& why)
      : std::runtime_error(where + ": " + why), where_(where), why_(why) {}
  // The same error seen from one level out: `outer` is a key or an array index "[i]".
  FieldError inside(const std::string& outer) const {
    return {outer + (where_.front() == '[' ? "" : ".") + where_, why_};
  }

 private:
  std::string where_, why_;
};

// Runs `read`; what it throws is located at `where`.
template <class Read>
void located(const std::string& where, Read&& read) {
  try {
    read();
  } catch (const FieldError& e) {
    throw e.inside(where);
  } catch (const std::exception& e) {
    throw FieldError(where, e.what());
  }
}

// The rule for doubles (results.hpp): NaN <-> null, +-infinity <-> "inf" / "-inf".
json encode(double v) {
  if (std::isnan(v)) return nullptr;
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}
template <class T>
json encode(const T& v) {
  return v;
}
template <class T>
json encode(const std::vector<T>& v) {
  json a = json::array();
  for (const T& x : v) a.push_back(encode(x));
  return a;
}

void decode(const json& j, std::string_view key, double& v) {
  if (j.is_number()) {
    v = j.get<double>();
  } else if (j.is_null()) {
    // NaN; but contacts/100 m is never NaN, and a null there is the +inf of a file written
    // before infinities were written as "inf" (results.hpp).
    v = key == "contacts_per_100m" ? kInf : kNaN;
  } else if (j == "inf" || j == "-inf") {
    v = j == "inf" ? kInf : -kInf;
  } else {
    throw std::runtime_error("expected a number, null, \"inf\" or \"-inf\", got " + j.dump());
  }
}
template <class T>
void decode(const json& j, std::string_view, T& v) {
  j.get_to(v);
}
template <class T>
void decode(const json& j, std::string_view key, std::vector<T>& v) {
  if (!j.is_array())
    throw std::runtime_error(std::string("expected an array, got ") + j.type_name());
  v.resize(j.size());
  for (std::size_t i = 0; i < j.size(); ++i) {
    located("[" + std::to_string(i) + "]", [&] { decode(j[i], key, v[i]); });
  }
}

// Each struct's members under their keys, for the struct const (writing) or not (reading).
template <class T, class S>
concept Either = std::same_as<std::remove_const_t<T>, S>;

// The third argument of a field added after results.json files were first written: a file
// without it still reads, the member keeping its default (NaN, "" or 0).
struct AddedLater {};
constexpr AddedLater added_later;

// The blocked-ahead members, in the episode's and the group's field lists alike.
template <class S, class F>
void blocked_ahead_fields(S& s, F&& f) {
  f("blocked_ahead_rule", s.blocked_ahead_rule, added_later);
  f("blocked_ahead_frames", s.blocked_ahead.frames, added_later);
  f("blocked_ahead_right", s.blocked_ahead.right, added_later);
  f("blocked_ahead_truly_blocked", s.blocked_ahead.truly_blocked, added_later);
  f("blocked_ahead_false_open", s.blocked_ahead.false_open, added_later);
  f("blocked_ahead_false_blocked", s.blocked_ahead.false_blocked, added_later);
  f("blocked_ahead_right_fraction", s.blocked_ahead_rates.right, added_later);
  f("blocked_ahead_false_open_rate", s.blocked_ahead_rates.false_open, added_later);
  f("blocked_ahead_false_blocked_rate", s.blocked_ahead_rates.false_blocked, added_later);
}

template <Either<GroupResult> G, class F>
void fields(G& g, F&& f) {
  f("variant", g.variant);
  f("seed", g.seed);
  f("world", g.world);
  f("episodes", g.episodes);
  f("collision_free", g.collision_free);
  f("collision_free_fraction", g.collision_free_fraction);
  f("frames", g.frames);
  f("mse", g.mse);
  f("front_mse", g.front_mse);
  f("baseline_mean_mse", g.baseline_mean_mse);
  f("per_cell_mse", g.per_cell_mse);
  f("contacts", g.contacts);
  f("distance_m", g.distance_m);
  f("contacts_per_100m", g.contacts_per_100m);
  f("interventions", g.interventions);
  f("duration_s", g.duration_s);
  f("blocked_s", g.blocked_s);
  f("blocked_fraction", g.blocked_fraction);
  f("coverage", g.coverage);
  f("cell0_mse", g.cell0_mse, added_later);
  blocked_ahead_fields(g, f);
  f("laser_episodes", g.laser_episodes, added_later);
  f("laser_coverage", g.laser_coverage, added_later);
  f("coverage_vs_laser", g.coverage_vs_laser, added_later);
  f("laser_blocked_fraction", g.laser_blocked_fraction, added_later);
  f("blocked_vs_laser", g.blocked_vs_laser, added_later);
}

// An episode's metrics sit beside its identity, under the names results.json has always had.
template <Either<EpisodeResult> E, class F>
void fields(E& e, F&& f) {
  auto& m = e.metrics;
  f("run", e.run_id);
  f("variant", e.variant);
  f("seed", e.seed);
  f("world", e.world);
  f("episode", e.episode);
  f("duration_s", m.duration_s);
  f("frames", m.frames);
  f("cells", m.cell_count);
  f("mse", m.mse);
  f("stored_mse", m.stored_mse);
  f("per_cell_mse", m.per_cell_mse);
  f("front_cells", m.front);
  f("front_mse", m.front_mse);
  f("baseline_mean_mse", m.baseline_mean_mse);
  f("cell0_mse", m.cell0_mse, added_later);
  blocked_ahead_fields(m, f);
  f("contacts", m.contacts);
  f("distance_m", m.distance_m);
  f("contacts_per_100m", m.contacts_per_100m);
  f("interventions", m.interventions);
  f("blocked_s", m.blocked_s);
  f("blocked_fraction", m.blocked_fraction);
  f("commanded_blocked_s", m.commanded_blocked_s);
  f("coverage", m.coverage.fraction);
  f("coverage_cells", m.coverage.visited);
  f("reachable_cells", m.coverage.reachable);
  f("collision_free", m.collision_free);
  f("damage", e.damage);
}

template <Either<TrainingResult> T, class F>
void fields(T& t, F&& f) {
  f("variant", t.variant);
  f("seed", t.seed);
  f("cycle", t.cycle);
  f("runs", t.runs);
  f("samples", t.samples);
  f("mean_loss", t.mean_loss);
  f("first10_loss", t.first10_loss);
  f("last10_loss", t.last10_loss);
  f("interventions", t.interventions);
  f("contacts", t.contacts);
  f("distance_m", t.distance_m);
}

template <Either<TargetCheck> T, class F>
void fields(T& t, F&& f) {
  f("variant", t.variant);
  f("metric", t.metric);
  f("target", t.target);
  f("measured", t.measured);
  f("evaluated", t.evaluated);
  f("pass", t.pass);
}

template <Either<Results> R, class F>
void fields(R& r, F&& f) {
  f("protocol", r.protocol);
  f("started_utc", r.started_utc);
  f("bcnav_version", r.bcnav_version);
  f("bcnav_revision", r.bcnav_revision);
  f("runs_total", r.runs_total);
  f("runs_used", r.runs_used);
  f("skipped", r.skipped);
  f("episodes", r.episodes);
  f("groups", r.groups);
  f("variants", r.variants);
  f("training", r.training);
  f("targets", r.targets);
  f("claims", r.claims);
  f("notes", r.notes);
}

template <class S>
void write_fields(json& j, const S& s) {
  j = json::object();
  fields(s, [&](const char* key, const auto& member, auto... /*added_later*/) {
    j[key] = encode(member);
  });
}

template <class S>
void read_fields(const json& j, S& s) {
  if (!j.is_object())
    throw std::runtime_error(std::string("expected an object, got ") + j.type_name());
  fields(s, [&](const char* key, auto& member, auto... added) {
    located(key, [&] {
      const auto it = j.find(key);
      if (it == j.end()) {
        // A field added later is absent from older files: the default stays.
        if constexpr (sizeof...(added) == 0) throw std::runtime_error("missing");
        return;
      }
      decode(*it, key, member);
    });
  });
}

}  // namespace

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(SkippedRun, id, status, error)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ClaimCheck, claim, evidence, verdict)

// The structs with a fields() list; nlohmann finds these by argument-dependent lookup.
template <class S>
concept Listed = std::same_as<S, GroupResult> || std::same_as<S, EpisodeResult> ||
    std::same_as<S, TrainingResult> || std::same_as<S, TargetCheck> || std::same_as<S, Results>;

template <Listed S>
void to_json(json& j, const S& s) {
  write_fields(j, s);
}
template <Listed S>
void from_json(const json& j, S& s) {
  read_fields(j, s);
}

namespace {

void write_file(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw std::runtime_error("cannot write " + tmp);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + tmp);
  }
  fs::rename(tmp, path);
}

std::string seed_text(std::uint64_t s) { return s == 0 ? "all" : std::to_string(s); }

// A value that may be absent (NaN: not measured, or an older results.json) as "-".
std::string opt(double v, int prec) { return std::isnan(v) ? "-" : fmt(v, prec); }
std::string opt_percent(double fraction, int prec) {
  return std::isnan(fraction) ? "-" : fmt(100 * fraction, prec) + "%";
}
std::string opt_points(double fraction_difference) {
  if (std::isnan(fraction_difference)) return "-";
  return (fraction_difference >= 0 ? "+" : "") + fmt(100 * fraction_difference, 1);
}

}  // namespace

void write_results(const Results& r, const std::string& experiment_dir) {
  write_file((fs::path(experiment_dir) / "results.json").string(), json(r).dump(2) + "\n");

  std::ostringstream md;
  md << "# Results\n\nProtocol `" << r.protocol << "`, started " << r.started_utc << ", bcnav "
     << r.bcnav_version << " (" << r.bcnav_revision << "). Runs: " << r.runs_used << " of "
     << r.runs_total << " used.\n\n";
  if (!r.skipped.empty()) {
    md << "## Runs not used (" << r.skipped.size() << ")\n\n| run | status | error |\n|---|---|---|\n";
    for (const SkippedRun& s : r.skipped) md << "| " << s.id << " | " << s.status << " | " << s.error << " |\n";
    md << "\n";
  }
  // Two tables per grouping: how the robot drove, and what the CNN predicted.
  auto group_table = [&](const std::vector<GroupResult>& gs) {
    md << "Driving:\n\n| variant | seed | world | episodes | collision-free | contacts | distance m "
          "| contacts/100 m | interventions | blocked s | blocked | blocked - laser (points) "
          "| coverage | coverage / laser |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const GroupResult& g : gs) {
      md << "| " << g.variant << " | " << seed_text(g.seed) << " | " << g.world << " | " << g.episodes
         << " | " << g.collision_free << "/" << g.episodes << " | " << g.contacts << " | "
         << fmt(g.distance_m, 1) << " | " << fmt(g.contacts_per_100m, 2) << " | " << g.interventions
         << " | " << fmt(g.blocked_s, 1) << " | " << opt_percent(g.blocked_fraction, 0) << " | "
         << opt_points(g.blocked_vs_laser) << " | " << fmt(100 * g.coverage, 1) << "% | "
         << opt(g.coverage_vs_laser, 2) << " |\n";
    }
    md << "\nPrediction:\n\n| variant | seed | world | frames | MSE | cell 0 MSE | front MSE "
          "| mean-baseline MSE | blocked-ahead rule | blocked ahead right | false-open "
          "| false-blocked |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const GroupResult& g : gs) {
      const bool decided = g.blocked_ahead.frames > 0;
      md << "| " << g.variant << " | " << seed_text(g.seed) << " | " << g.world << " | " << g.frames
         << " | " << fmt(g.mse, 4) << " | " << opt(g.cell0_mse, 4) << " | " << fmt(g.front_mse, 4)
         << " | " << fmt(g.baseline_mean_mse, 4) << " | "
         << (g.blocked_ahead_rule.empty() ? "-" : g.blocked_ahead_rule) << " | "
         << (decided ? opt_percent(g.blocked_ahead_rates.right, 1) : "-") << " | "
         << (decided ? opt_percent(g.blocked_ahead_rates.false_open, 1) + " of " +
                           std::to_string(g.blocked_ahead.truly_blocked)
                     : "-")
         << " | "
         << (decided ? opt_percent(g.blocked_ahead_rates.false_blocked, 1) + " of " +
                           std::to_string(g.blocked_ahead.frames - g.blocked_ahead.truly_blocked)
                     : "-")
         << " |\n";
    }
    md << "\n";
  };
  md << "## Per variant (all seeds and test worlds)\n\n";
  group_table(r.variants);
  md << "## Per variant, seed and test world\n\n";
  group_table(r.groups);
  md << "## Targets\n\n| variant | metric | target | measured | result |\n|---|---|---|---|---|\n";
  for (const TargetCheck& t : r.targets) {
    md << "| " << t.variant << " | " << t.metric << " | " << t.target << " | "
       << (t.evaluated ? fmt(t.measured, 3) : "-") << " | "
       << (!t.evaluated ? "not evaluated" : t.pass ? "pass" : "FAIL") << " |\n";
  }
  md << "\n## The paper's claims\n\n| claim | measured | verdict |\n|---|---|---|\n";
  for (const ClaimCheck& c : r.claims) md << "| " << c.claim << " | " << c.evidence << " | " << c.verdict << " |\n";
  md << "\n## Training\n\n| variant | seed | cycle | runs | samples | mean loss | first 10% | last 10% "
        "| interventions | contacts |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const TrainingResult& t : r.training) {
    md << "| " << t.variant << " | " << t.seed << " | " << (t.cycle == 0 ? "all" : std::to_string(t.cycle))
       << " | " << t.runs << " | " << t.samples << " | " << fmt(t.mean_loss, 4) << " | "
       << fmt(t.first10_loss, 4) << " | " << fmt(t.last10_loss, 4) << " | " << t.interventions << " | "
       << t.contacts << " |\n";
  }
  md << "\n## Definitions\n\n";
  for (const std::string& n : r.notes) md << "- " << n << "\n";
  write_file((fs::path(experiment_dir) / "results.md").string(), md.str());
}

Results read_results(const std::string& results_json) {
  return read_json_file<Results>(results_json, "results file");
}

std::string format_results_table(const Results& r) {
  std::ostringstream o;
  char line[256];
  auto row = [&](const GroupResult& g) {
    std::snprintf(line, sizeof line,
                  "%-7s %-4s %-18.18s %4d %5d/%-3d %7s %7s %7s %5d %8s %7s %5d %7s %6s\n",
                  g.variant.c_str(), seed_text(g.seed).c_str(), g.world.c_str(), g.episodes,
                  g.collision_free, g.episodes, fmt(g.mse, 4).c_str(), fmt(g.front_mse, 4).c_str(),
                  fmt(g.baseline_mean_mse, 4).c_str(), g.contacts, fmt(g.distance_m, 1).c_str(),
                  fmt(g.contacts_per_100m, 2).c_str(), g.interventions, fmt(g.blocked_s, 1).c_str(),
                  (fmt(100 * g.coverage, 1) + "%").c_str());
    o << line;
  };
  std::snprintf(line, sizeof line, "%-7s %-4s %-18s %4s %9s %7s %7s %7s %5s %8s %7s %5s %7s %6s\n",
                "variant", "seed", "world", "eps", "coll-free", "MSE", "frontMSE", "meanMSE", "cont",
                "dist m", "c/100m", "intv", "block s", "cover");
  o << "runs: " << r.runs_used << " of " << r.runs_total << " used";
  if (!r.skipped.empty()) {
    o << "; not used (" << r.skipped.size() << "):\n";
    // One per line, the reason cut to the table's width (results.md has it in full).
    for (const SkippedRun& s : r.skipped) {
      std::string l = "  " + s.id + " [" + s.status + "]" + (s.error.empty() ? "" : ": " + s.error);
      if (l.size() > 118) l = l.substr(0, 115) + "...";
      o << l << "\n";
    }
  } else {
    o << "\n";
  }
  o << line;
  for (const GroupResult& g : r.groups) row(g);
  o << std::string(118, '-') << "\n";
  for (const GroupResult& g : r.variants) row(g);
  // The navigation measures beside the laser's, per variant.
  std::snprintf(line, sizeof line, "\n%-7s %-4s %-18s %9s %-9s %9s %10s %13s %10s %13s\n", "variant",
                "seed", "world", "cell0MSE", "rule", "ahead ok", "false-open", "false-blocked",
                "cover/las", "blocked-las");
  o << line;
  for (const GroupResult& g : r.variants) {
    std::snprintf(line, sizeof line, "%-7s %-4s %-18.18s %9s %-9.9s %9s %10s %13s %10s %13s\n",
                  g.variant.c_str(), seed_text(g.seed).c_str(), g.world.c_str(),
                  opt(g.cell0_mse, 4).c_str(),
                  g.blocked_ahead_rule.empty() ? "-" : g.blocked_ahead_rule.c_str(),
                  opt_percent(g.blocked_ahead_rates.right, 1).c_str(),
                  opt_percent(g.blocked_ahead_rates.false_open, 1).c_str(),
                  opt_percent(g.blocked_ahead_rates.false_blocked, 1).c_str(),
                  opt(g.coverage_vs_laser, 2).c_str(), (std::isnan(g.blocked_vs_laser) ? std::string("-") : opt_points(g.blocked_vs_laser) + " pt").c_str());
    o << line;
  }
  o << "\ntargets:\n";
  for (const TargetCheck& t : r.targets) {
    o << "  " << t.variant << " " << t.metric << " " << t.target << ": "
      << (t.evaluated ? fmt(t.measured, 3) + (t.pass ? " pass" : " FAIL") : "not evaluated") << "\n";
  }
  o << "paper claims:\n";
  for (const ClaimCheck& c : r.claims) o << "  [" << c.verdict << "] " << c.claim << ": " << c.evidence << "\n";
  if (!r.training.empty()) {
    o << "training (loss first 10% -> last 10%):\n";
    for (const TrainingResult& t : r.training) {
      o << "  " << t.variant << " seed " << t.seed << " cycle "
        << (t.cycle == 0 ? std::string("all") : std::to_string(t.cycle)) << ": " << fmt(t.first10_loss, 4)
        << " -> " << fmt(t.last10_loss, 4) << " (" << t.samples << " samples, " << t.interventions
        << " interventions)\n";
    }
  }
  return o.str();
}

}  // namespace bcnav::tools::analysis
