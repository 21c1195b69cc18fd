// The experiment's results: per variant, seed and test world, what the CNN predicted against
// the laser-derived labels and how the robot drove, beside the baselines and the paper's
// claims. Computed from the runs in the manifest (their recordings and event logs); written as
// results.json and results.md in the experiment folder.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "tools/analysis/manifest.hpp"
#include "tools/analysis/metrics.hpp"

namespace bcnav::tools::analysis {

// A run that contributed nothing: not done in the manifest (pending, failed, interrupted), or
// done but its files could not be read (status "unreadable", error says which file and why).
struct SkippedRun {
  std::string id;
  std::string status;
  std::string error;
};

// One test episode (one test run).
struct EpisodeResult {
  std::string run_id;
  std::string variant;
  std::uint64_t seed = 0;
  std::string world;
  int episode = 0;
  EpisodeMetrics metrics;
  std::vector<std::string> damage;  // the recording's damage, if any
};

// Test episodes aggregated: per (variant, seed, world), and per variant over all seeds and
// worlds (seed 0, world "all"). Contacts, distance, interventions, blocked time sum over the
// episodes; MSEs are means over all frames of the episodes (frame-weighted); coverage is the
// mean over episodes.
struct GroupResult {
  std::string variant;
  std::uint64_t seed = 0;  // 0: all seeds
  std::string world;       // "all": all test worlds
  int episodes = 0;
  int collision_free = 0;  // episodes with 0 contacts
  double collision_free_fraction = 0;
  int frames = 0;
  double mse = 0;
  double front_mse = 0;
  double baseline_mean_mse = 0;  // the per-cell-mean predictor (frame-weighted over episodes)
  std::vector<double> per_cell_mse;
  int contacts = 0;
  double distance_m = 0;
  double contacts_per_100m = 0;  // contacts / distance * 100 (+inf: contacts without distance)
  int interventions = 0;
  double duration_s = 0;
  double blocked_s = 0;
  double blocked_fraction = 0;  // blocked_s / duration_s
  double coverage = 0;          // mean over episodes of the covered fraction
  // Added after the first results.json files: a file without them reads NaN, "" and 0.
  double cell0_mse = std::numeric_limits<double>::quiet_NaN();  // frame-weighted
  // The driving policy's blocked-ahead decision, targets against predictions, summed over the
  // episodes' frames (blocked_ahead.hpp); rule "mixed" when the episodes' rules differ.
  std::string blocked_ahead_rule;
  BlockedAheadCounts blocked_ahead;
  BlockedAheadRates blocked_ahead_rates{std::numeric_limits<double>::quiet_NaN(),
                                        std::numeric_limits<double>::quiet_NaN(),
                                        std::numeric_limits<double>::quiet_NaN()};
  // Against the laser baseline in the same episodes (same seed, world and episode index; the
  // group's episodes without a laser counterpart are left out of these). NaN without any.
  int laser_episodes = 0;  // episodes matched with a laser episode
  double laser_coverage = std::numeric_limits<double>::quiet_NaN();     // mean over the matched
  double coverage_vs_laser = std::numeric_limits<double>::quiet_NaN();  // mean coverage / laser's
  double laser_blocked_fraction = std::numeric_limits<double>::quiet_NaN();
  // Blocked fraction over the matched episodes minus the laser's (x 100: percentage points).
  double blocked_vs_laser = std::numeric_limits<double>::quiet_NaN();
};

// Training, from the train runs' event logs: per (variant, seed, cycle), and cycle 0 = all
// cycles of that variant and seed. "First/last 10%" are the first and last tenth (at least
// one sample) of the training rows in run order (worlds in manifest order).
struct TrainingResult {
  std::string variant;
  std::uint64_t seed = 0;
  int cycle = 0;
  int runs = 0;
  std::uint64_t samples = 0;  // training rows
  double mean_loss = 0;
  double first10_loss = 0;
  double last10_loss = 0;
  int interventions = 0;  // safety-layer take-overs (meaningful in the CNN-driven cycle)
  int contacts = 0;
  double distance_m = 0;
};

// One target of the issue, for one variant, with the measured value.
struct TargetCheck {
  std::string variant;
  std::string metric;      // a GroupResult field: "contacts_per_100m", "collision_free_fraction",
                           // "coverage_vs_laser", "blocked_vs_laser", "cell0_mse",
                           // "blocked_ahead_right", "front_mse", "mse" (below the mean baseline)
  std::string target;      // e.g. "<= 1"
  double measured = 0;     // NaN when not evaluated
  bool evaluated = false;  // false: no test episode of this variant, or the value is not
                           // measured (NaN: no frames, no laser episodes to compare with)
  bool pass = false;
};

// One of the paper's claims with the evidence measured here.
struct ClaimCheck {
  std::string claim;     // as the paper states it
  std::string evidence;  // the numbers, in words
  std::string verdict;   // "reproduced" | "not reproduced" | "not tested"
};

struct Results {
  std::string protocol;
  std::string started_utc;
  std::string bcnav_version, bcnav_revision;
  int runs_total = 0;
  int runs_used = 0;
  std::vector<SkippedRun> skipped;  // every run not used, with why
  std::vector<EpisodeResult> episodes;
  std::vector<GroupResult> groups;    // per (variant, seed, world), in manifest order
  std::vector<GroupResult> variants;  // per variant over all seeds and worlds
  std::vector<TrainingResult> training;
  std::vector<TargetCheck> targets;
  std::vector<ClaimCheck> claims;
  std::vector<std::string> notes;  // definitions and caveats, printed with the results
};

// Reads every finished run of `m` (paths relative to `experiment_dir`). Runs that failed or
// did not finish are listed as such, never silently dropped (results.cpp).
Results compute_results(const Manifest& m, const std::string& experiment_dir);
// results.json and results.md (format_results_markdown) into `experiment_dir`
// (results_json.cpp, as read_results).
//
// results.json holds every field of `Results`, one writer and one reader for both. JSON has
// no NaN and no infinity, so a double that is not finite is written as null (NaN: no value,
// e.g. the measured value of a target not evaluated) or as the string "inf" / "-inf", and
// read back as the same value. One exception, for files written before infinities were
// written as "inf": a null contacts_per_100m reads as +inf (contacts with no distance, the
// only value that ratio had that JSON cannot hold; it is never NaN).
void write_results(const Results& r, const std::string& experiment_dir);
// results.json as write_results wrote it. Every field must be there, except those added after
// the first files were written (GroupResult and EpisodeMetrics say which), which read as NaN,
// "" or 0 when absent; throws
// std::runtime_error naming the file and what is wrong (cannot open, not JSON, a field
// missing or of the wrong type).
Results read_results(const std::string& results_json);
// The text of results.md: the tables, targets, claims, training and definitions
// (results_tables.cpp, as the terminal table).
std::string format_results_markdown(const Results& r);
// The table printed at the end of bcnav-experiment (plain text, fits 120 columns).
std::string format_results_table(const Results& r);

}  // namespace bcnav::tools::analysis
