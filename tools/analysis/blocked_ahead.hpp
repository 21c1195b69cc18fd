// "Blocked ahead" as the CNN-driving policy decides it, applied to each recorded camera frame
// twice: to the laser-derived target activations (the truth) and to the CNN's predictions. How
// often the two decisions agree, and which way they disagree, says whether the CNN's output
// is good enough to drive by - an MSE cannot tell a harmless error from one that opens a wall.
// The rule's cells and threshold come from the policy's own config struct (firmware_like/nav),
// with its defaults, which are what the controller runs with; nothing is copied here.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "tools/analysis/track.hpp"

namespace bcnav::tools::analysis {

enum class BlockedAheadRule {
  kNone,       // the prediction decides nothing (laser or blind drives, or not boundary cells)
  kClearance,  // nav::ClearancePolicy: a centre cell at or above block_activation
  kPaper,      // nav::CnnPaperPolicy: front cells' mean above the mean of all cells
};

// The rule of a run driven by `policy` ("clearance" | "paper"; anything else: kNone) on
// `cells` (boundary cells "b8", "b12", "b24"; grid or head-direction cells: kNone, the laser
// drives those runs).
BlockedAheadRule blocked_ahead_rule(std::string_view policy, std::string_view cells);
// "clearance", "paper", or "" for kNone (as results.json stores it).
std::string blocked_ahead_rule_name(BlockedAheadRule rule);
// The rule in words with the policy's numbers, e.g. for results.md's definitions.
std::string blocked_ahead_rule_text(BlockedAheadRule rule);

// The policy's per-frame test on d activations (cell 0 straight ahead, counter-clockwise):
//  clearance: the largest centre cell (within +-centre_half_angle_rad), clamped to [0, 1], is
//    at least block_activation;
//  paper: the mean of the front cells (within +-front_cells_half_angle_rad) is above the mean
//    of all d cells (the paper's threshold is relative: the mean of all cells).
// No cells, or a NaN among them, is blocked, as both policies read it. kNone: false.
// This is the instantaneous decision; the clearance policy adds smoothing and hysteresis on
// top of it while driving, which a per-frame comparison of two activation sets leaves out.
bool blocked_ahead(BlockedAheadRule rule, std::span<const float> activations);

// Frames of one or more episodes, decided on the targets (truth) and on the predictions.
struct BlockedAheadCounts {
  int frames = 0;         // frames with cells, decided both ways
  int right = 0;          // the prediction's decision equals the target's
  int truly_blocked = 0;  // the targets say blocked
  int false_open = 0;     // truly blocked, predicted open: the dangerous error
  int false_blocked = 0;  // truly open, predicted blocked: the robot turns for nothing
};
void add_counts(BlockedAheadCounts& sum, const BlockedAheadCounts& more);

// The counts over `frames` (frames with count <= 0 are skipped); all zero for kNone.
BlockedAheadCounts count_blocked_ahead(BlockedAheadRule rule,
                                       const std::vector<FrameSample>& frames);

// Fractions of the counts; NaN when the denominator is 0 (nothing to decide, or no truly
// blocked / truly open frame).
struct BlockedAheadRates {
  double right = 0;          // right / frames
  double false_open = 0;     // false_open / truly_blocked
  double false_blocked = 0;  // false_blocked / (frames - truly_blocked)
};
BlockedAheadRates blocked_ahead_rates(const BlockedAheadCounts& counts);

}  // namespace bcnav::tools::analysis
