// results.md and the terminal table bcnav-experiment prints at the end: the results as text,
// per variant and per (variant, seed, world), with the targets, the paper's claims and the
// training.
#include <cmath>
#include <cstdio>
#include <sstream>

#include "tools/analysis/number_text.hpp"
#include "tools/analysis/results.hpp"

namespace bcnav::tools::analysis {
namespace {

std::string seed_text(std::uint64_t s) {
  return s == 0 ? "all" : std::to_string(s);
}

// A value that may be absent (NaN: not measured, or an older results.json) as "-".
std::string opt(double v, int prec) {
  return std::isnan(v) ? "-" : fmt(v, prec);
}
std::string opt_percent(double fraction, int prec) {
  return std::isnan(fraction) ? "-" : fmt(100 * fraction, prec) + "%";
}
std::string opt_points(double fraction_difference) {
  if (std::isnan(fraction_difference)) return "-";
  return (fraction_difference >= 0 ? "+" : "") + fmt(100 * fraction_difference, 1);
}

}  // namespace

std::string format_results_markdown(const Results& r) {
  std::ostringstream md;
  md << "# Results\n\nProtocol `" << r.protocol << "`, started " << r.started_utc << ", bcnav "
     << r.bcnav_version << " (" << r.bcnav_revision << "). Runs: " << r.runs_used << " of "
     << r.runs_total << " used.\n\n";
  if (!r.skipped.empty()) {
    md << "## Runs not used (" << r.skipped.size()
       << ")\n\n| run | status | error |\n|---|---|---|\n";
    for (const SkippedRun& s : r.skipped)
      md << "| " << s.id << " | " << s.status << " | " << s.error << " |\n";
    md << "\n";
  }
  // Two tables per grouping: how the robot drove, and what the CNN predicted.
  auto group_table = [&](const std::vector<GroupResult>& gs) {
    md << "Driving:\n\n| variant | seed | world | episodes | collision-free | contacts | distance "
          "m "
          "| contacts/100 m | interventions | blocked s | blocked | blocked - laser (points) "
          "| coverage | coverage / laser |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const GroupResult& g : gs) {
      md << "| " << g.variant << " | " << seed_text(g.seed) << " | " << g.world << " | "
         << g.episodes << " | " << g.collision_free << "/" << g.episodes << " | " << g.contacts
         << " | " << fmt(g.distance_m, 1) << " | " << fmt(g.contacts_per_100m, 2) << " | "
         << g.interventions << " | " << fmt(g.blocked_s, 1) << " | "
         << opt_percent(g.blocked_fraction, 0) << " | " << opt_points(g.blocked_vs_laser) << " | "
         << fmt(100 * g.coverage, 1) << "% | " << opt(g.coverage_vs_laser, 2) << " |\n";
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
       << (!t.evaluated ? "not evaluated"
           : t.pass     ? "pass"
                        : "FAIL")
       << " |\n";
  }
  md << "\n## The paper's claims\n\n| claim | measured | verdict |\n|---|---|---|\n";
  for (const ClaimCheck& c : r.claims)
    md << "| " << c.claim << " | " << c.evidence << " | " << c.verdict << " |\n";
  md << "\n## Training\n\n| variant | seed | cycle | runs | samples | mean loss | first 10% | last "
        "10% "
        "| interventions | contacts |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const TrainingResult& t : r.training) {
    md << "| " << t.variant << " | " << t.seed << " | "
       << (t.cycle == 0 ? "all" : std::to_string(t.cycle)) << " | " << t.runs << " | " << t.samples
       << " | " << fmt(t.mean_loss, 4) << " | " << fmt(t.first10_loss, 4) << " | "
       << fmt(t.last10_loss, 4) << " | " << t.interventions << " | " << t.contacts << " |\n";
  }
  md << "\n## Definitions\n\n";
  for (const std::string& n : r.notes) md << "- " << n << "\n";
  return md.str();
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
                "variant", "seed", "world", "eps", "coll-free", "MSE", "frontMSE", "meanMSE",
                "cont", "dist m", "c/100m", "intv", "block s", "cover");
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
  std::snprintf(line, sizeof line, "\n%-7s %-4s %-18s %9s %-9s %9s %10s %13s %10s %13s\n",
                "variant", "seed", "world", "cell0MSE", "rule", "ahead ok", "false-open",
                "false-blocked", "cover/las", "blocked-las");
  o << line;
  for (const GroupResult& g : r.variants) {
    std::snprintf(
        line, sizeof line, "%-7s %-4s %-18.18s %9s %-9.9s %9s %10s %13s %10s %13s\n",
        g.variant.c_str(), seed_text(g.seed).c_str(), g.world.c_str(), opt(g.cell0_mse, 4).c_str(),
        g.blocked_ahead_rule.empty() ? "-" : g.blocked_ahead_rule.c_str(),
        opt_percent(g.blocked_ahead_rates.right, 1).c_str(),
        opt_percent(g.blocked_ahead_rates.false_open, 1).c_str(),
        opt_percent(g.blocked_ahead_rates.false_blocked, 1).c_str(),
        opt(g.coverage_vs_laser, 2).c_str(),
        (std::isnan(g.blocked_vs_laser) ? std::string("-") : opt_points(g.blocked_vs_laser) + " pt")
            .c_str());
    o << line;
  }
  o << "\ntargets:\n";
  for (const TargetCheck& t : r.targets) {
    o << "  " << t.variant << " " << t.metric << " " << t.target << ": "
      << (t.evaluated ? fmt(t.measured, 3) + (t.pass ? " pass" : " FAIL") : "not evaluated")
      << "\n";
  }
  o << "paper claims:\n";
  for (const ClaimCheck& c : r.claims)
    o << "  [" << c.verdict << "] " << c.claim << ": " << c.evidence << "\n";
  if (!r.training.empty()) {
    o << "training (loss first 10% -> last 10%):\n";
    for (const TrainingResult& t : r.training) {
      o << "  " << t.variant << " seed " << t.seed << " cycle "
        << (t.cycle == 0 ? std::string("all") : std::to_string(t.cycle)) << ": "
        << fmt(t.first10_loss, 4) << " -> " << fmt(t.last10_loss, 4) << " (" << t.samples
        << " samples, " << t.interventions << " interventions)\n";
    }
  }
  return o.str();
}

}  // namespace bcnav::tools::analysis
