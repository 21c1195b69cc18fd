// The policies' "blocked ahead" tests on recorded activations: the cells and thresholds are read
// from nav::ClearancePolicyConfig and nav::CnnPaperPolicyConfig (defaults, as the controller
// runs them) and the front cells from cells::is_front_cell, the policies' own selection.
#include "tools/analysis/blocked_ahead.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <numbers>

#include "firmware_like/cells/front_cells.hpp"
#include "firmware_like/nav/clearance_policy.hpp"
#include "firmware_like/nav/cnn_paper_policy.hpp"

namespace bcnav::tools::analysis {
namespace {

bool any_nan(std::span<const float> a) {
  return std::any_of(a.begin(), a.end(), [](float x) { return std::isnan(x); });
}

bool clearance_blocked(std::span<const float> a) {
  const fw::nav::ClearancePolicyConfig config{};
  const int d = static_cast<int>(a.size());
  double centre_max = 0.0;
  for (int t = 0; t < d; ++t) {
    if (!fw::cells::is_front_cell(t, d, config.centre_half_angle_rad)) continue;
    const double f = std::clamp(static_cast<double>(a[static_cast<std::size_t>(t)]), 0.0, 1.0);
    centre_max = std::max(centre_max, f);
  }
  return centre_max >= config.block_activation;
}

bool paper_blocked(std::span<const float> a) {
  const fw::nav::CnnPaperPolicyConfig config{};
  const int d = static_cast<int>(a.size());
  double all = 0.0, front = 0.0;
  int n_front = 0;
  for (int t = 0; t < d; ++t) {
    const double f = static_cast<double>(a[static_cast<std::size_t>(t)]);
    all += f;
    if (fw::cells::is_front_cell(t, d, config.front_cells_half_angle_rad)) {
      front += f;
      ++n_front;
    }
  }
  return n_front == 0 || front / n_front > all / d;
}

double ratio(int num, int den) {
  return den > 0 ? static_cast<double>(num) / den : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

BlockedAheadRule blocked_ahead_rule(std::string_view policy, std::string_view cells) {
  if (cells.empty() || cells.front() != 'b') return BlockedAheadRule::kNone;
  if (policy == "clearance") return BlockedAheadRule::kClearance;
  if (policy == "paper") return BlockedAheadRule::kPaper;
  return BlockedAheadRule::kNone;
}

std::string blocked_ahead_rule_name(BlockedAheadRule rule) {
  switch (rule) {
    case BlockedAheadRule::kClearance:
      return "clearance";
    case BlockedAheadRule::kPaper:
      return "paper";
    case BlockedAheadRule::kNone:
      break;
  }
  return "";
}

std::string blocked_ahead_rule_text(BlockedAheadRule rule) {
  char b[200];
  switch (rule) {
    case BlockedAheadRule::kClearance: {
      const fw::nav::ClearancePolicyConfig c{};
      std::snprintf(b, sizeof b,
                    "clearance: the largest cell within +-%.0f degrees of straight ahead is at "
                    "least %.2f",
                    c.centre_half_angle_rad * 180.0 / std::numbers::pi, c.block_activation);
      return b;
    }
    case BlockedAheadRule::kPaper: {
      const fw::nav::CnnPaperPolicyConfig c{};
      std::snprintf(b, sizeof b,
                    "paper: the mean of the cells within +-%.0f degrees of straight ahead is "
                    "above the mean of all cells",
                    c.front_cells_half_angle_rad * 180.0 / std::numbers::pi);
      return b;
    }
    case BlockedAheadRule::kNone:
      break;
  }
  return "none: the prediction does not drive";
}

bool blocked_ahead(BlockedAheadRule rule, std::span<const float> activations) {
  if (rule == BlockedAheadRule::kNone) return false;
  if (activations.empty() || any_nan(activations)) return true;
  return rule == BlockedAheadRule::kClearance ? clearance_blocked(activations)
                                              : paper_blocked(activations);
}

void add_counts(BlockedAheadCounts& sum, const BlockedAheadCounts& more) {
  sum.frames += more.frames;
  sum.right += more.right;
  sum.truly_blocked += more.truly_blocked;
  sum.false_open += more.false_open;
  sum.false_blocked += more.false_blocked;
}

BlockedAheadCounts count_blocked_ahead(BlockedAheadRule rule,
                                       const std::vector<FrameSample>& frames) {
  BlockedAheadCounts c;
  if (rule == BlockedAheadRule::kNone) return c;
  for (const FrameSample& f : frames) {
    if (f.count <= 0) continue;
    const auto n = static_cast<std::size_t>(std::min(f.count, kMaxCells));
    const bool truth = blocked_ahead(rule, std::span<const float>(f.target.data(), n));
    const bool said = blocked_ahead(rule, std::span<const float>(f.predicted.data(), n));
    ++c.frames;
    c.right += truth == said ? 1 : 0;
    c.truly_blocked += truth ? 1 : 0;
    c.false_open += truth && !said ? 1 : 0;
    c.false_blocked += !truth && said ? 1 : 0;
  }
  return c;
}

BlockedAheadRates blocked_ahead_rates(const BlockedAheadCounts& c) {
  return {ratio(c.right, c.frames), ratio(c.false_open, c.truly_blocked),
          ratio(c.false_blocked, c.frames - c.truly_blocked)};
}

}  // namespace bcnav::tools::analysis
