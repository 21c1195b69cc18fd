#include "tools/report/report.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "sim_backend/world/world_loader.hpp"
#include "tools/analysis/manifest.hpp"
#include "tools/analysis/track.hpp"
#include "tools/report/camera_frames.hpp"
#include "tools/report/figures/figures.hpp"
#include "tools/report/html.hpp"
#include "tools/report/results_file.hpp"

namespace bcnav::tools::report {

namespace fs = std::filesystem;
using analysis::RunEntry;
using analysis::Track;

namespace {

std::string safe_name(std::string s) {
  for (char& c : s) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-') c = '_';
  }
  return s;
}

std::string fmt(double v, int decimals) {
  if (!std::isfinite(v)) return "-";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

bool is_boundary_cells(const std::string& cells) {
  return !cells.empty() && cells[0] == 'b';
}

class Builder {
 public:
  Builder(std::string dir, const ReportOptions& options)
      : dir_(std::move(dir)), out_dir_((fs::path(dir_) / "report").string()), options_(options) {}

  ReportOutput run() {
    const std::string manifest_path = (fs::path(dir_) / "experiment.json").string();
    manifest_ = analysis::read_manifest(manifest_path);  // throws naming the file
    std::error_code ec;
    fs::create_directories(out_dir_, ec);
    if (ec) throw std::runtime_error(out_dir_ + ": cannot create: " + ec.message());

    page_.title = "bcnav experiment report: " + fs::path(dir_).filename().string();
    overview();
    load_runs();  // a finished run that cannot be read fails here, before any results are written
    load_results();
    training_figures();
    test_figures();
    summary();
    results_section();
    skipped_section();

    out_.html_path = (fs::path(out_dir_) / "index.html").string();
    write_page(page_, out_.html_path);
    return out_;
  }

 private:
  void overview() {
    Section s;
    s.heading = "Experiment";
    const auto& m = manifest_;
    std::vector<std::vector<std::string>> rows{{"field", "value"}};
    auto join = [](const auto& values) {
      std::ostringstream o;
      const char* sep = "";
      for (const auto& v : values) o << std::exchange(sep, ", ") << v;
      return o.str();
    };
    rows.push_back({"protocol", m.protocol});
    rows.push_back(
        {"segment / test episode (s)", fmt(m.segment_s, 0) + " / " + fmt(m.test_episode_s, 0)});
    std::set<int> cnn_cycles;  // the training cycles the CNN drove (each run's mode says so)
    for (const auto& r : m.runs)
      if (r.phase == "train" && r.mode == "train-cnn") cnn_cycles.insert(r.cycle);
    rows.push_back(
        {"cycles (CNN-driven)",
         std::to_string(m.cycles) + " (" + (cnn_cycles.empty() ? "none" : join(cnn_cycles)) + ")"});
    rows.push_back({"training worlds", join(m.train_worlds)});
    rows.push_back({"test worlds", join(m.test_worlds)});
    rows.push_back({"variants", join(m.variants)});
    rows.push_back({"seeds", join(m.seeds)});
    rows.push_back({"policy / inference", m.policy + " / " + m.infer});
    rows.push_back({"runs", std::to_string(m.runs.size())});
    rows.push_back({"started (UTC)", m.started_utc});
    rows.push_back({"bcnav", m.bcnav_version + " " + m.bcnav_revision});
    rows.push_back({"command", m.command});
    s.html = html_table(rows);
    page_.sections.push_back(std::move(s));
  }

  void skip(const RunEntry& r, const std::string& why) {
    skipped_.push_back({r.id, r.status, why});
    out_.notes.push_back("run " + r.id + " skipped: " + why);
  }

  void load_runs() {
    for (const auto& r : manifest_.runs) {
      if (r.status != "done") {
        skip(r, r.error.empty() ? "status " + r.status : r.error);
        continue;
      }
      if (r.recording.empty()) {
        skip(r, "no recording listed in experiment.json");
        continue;
      }
      const std::string rec = (fs::path(dir_) / r.recording).string();
      const std::string log = r.event_log.empty() ? "" : (fs::path(dir_) / r.event_log).string();
      try {
        tracks_[r.id] = std::make_unique<Track>(analysis::load_track(rec, log));
      } catch (const std::exception& e) {
        // A finished run whose recording cannot be read is bad input, not a gap to paper over.
        throw std::runtime_error("run " + r.id + ": " + e.what());
      }
    }
  }

  const Track* track(const RunEntry& r) const {
    const auto it = tracks_.find(r.id);
    return it == tracks_.end() ? nullptr : it->second.get();
  }

  const sim::World* world(const RunEntry& r) {
    const std::string key = r.world_path.empty() ? r.world : r.world_path;
    if (auto it = worlds_.find(key); it != worlds_.end()) return it->second.get();
    std::vector<std::string> tries;
    if (!r.world_path.empty()) {
      tries.push_back(r.world_path);
      if (fs::path(r.world_path).is_relative())
        tries.push_back((fs::path(dir_) / r.world_path).string());
    }
    if (!r.world.empty()) tries.push_back(r.world);
    std::string last_error = "no world named in experiment.json";
    for (const auto& t : tries) {
      try {
        auto w = std::make_unique<sim::World>(sim::load_world(t));
        return (worlds_[key] = std::move(w)).get();
      } catch (const std::exception& e) {
        last_error = e.what();
      }
    }
    out_.notes.push_back("world of run " + r.id + " not loaded: " + last_error);
    worlds_[key] = nullptr;
    return nullptr;
  }

  std::string save(const cv::Mat3b& img, const std::string& name) {
    const std::string path = (fs::path(out_dir_) / (name + ".png")).string();
    if (img.empty() || !cv::imwrite(path, img))
      throw std::runtime_error(path + ": cannot write PNG");
    out_.figures.push_back(path);
    return name + ".png";
  }

  int world_index(const RunEntry& r) const {
    const auto& w = manifest_.train_worlds;
    for (std::size_t i = 0; i < w.size(); ++i) {
      if (w[i] == r.world_path || w[i] == r.world) return static_cast<int>(i);
    }
    return static_cast<int>(w.size());
  }

  void training_figures() {
    Section s;
    s.heading = "Training loss (Figure 5)";
    std::map<std::pair<std::string, std::uint64_t>, std::vector<const RunEntry*>> groups;
    for (const auto& r : manifest_.runs) {
      if (r.phase == "train" && track(r) != nullptr) groups[{r.variant, r.seed}].push_back(&r);
    }
    for (auto& [key, runs] : groups) {
      // Protocol order: cycle, then the world's place in the training list (stable otherwise).
      std::stable_sort(runs.begin(), runs.end(), [&](const RunEntry* a, const RunEntry* b) {
        return std::pair(a->cycle, world_index(*a)) < std::pair(b->cycle, world_index(*b));
      });
      std::vector<figures::TrainingRun> tr;
      for (const auto* r : runs) tr.push_back({r, track(*r)});
      const std::string title =
          "Training loss, " + key.first + ", seed " + std::to_string(key.second);
      s.figures.push_back(
          {save(figures::training_loss(tr, title, manifest_.train_worlds),
                "loss_" + safe_name(key.first) + "_seed" + std::to_string(key.second)),
           title + ": every training sample's loss before its update, in run order"});
    }
    if (groups.empty()) s.paragraphs.push_back("No finished training runs in this experiment.");
    page_.sections.push_back(std::move(s));
  }

  // Per variant, the first seed with finished test runs; per test world its first episode.
  std::vector<const RunEntry*> test_runs_shown() const {
    std::vector<const RunEntry*> shown;
    std::map<std::string, std::uint64_t> seed_of;
    std::set<std::pair<std::string, std::string>> seen;
    for (const auto& r : manifest_.runs) {
      if (r.phase != "test" || track(r) == nullptr) continue;
      if (!seed_of.contains(r.variant)) seed_of[r.variant] = r.seed;
      if (seed_of[r.variant] != r.seed) continue;
      if (!seen.insert({r.variant, r.world}).second) continue;
      shown.push_back(&r);
    }
    return shown;
  }

  void test_figures() {
    Section traj{"Allocentric activations along the trajectory (Figure 6)", {}, {}, {}};
    Section loss{"Loss along the trajectory (Figure 7)", {}, {}, {}};
    Section grid{"Grid cells: true against predicted (Figure 8)", {}, {}, {}};
    Section cams{"Camera frames and their cells", {}, {}, {}};
    const auto shown = test_runs_shown();
    bool any_g24 = false;
    for (const RunEntry* r : shown) {
      const Track& t = *track(*r);
      const sim::World* w = world(*r);
      const std::string tag = safe_name(r->variant) + "_" + safe_name(r->world);
      const std::string who = r->variant + " (seed " + std::to_string(r->seed) + ") in " + r->world;
      if (t.frames.empty()) {
        loss.paragraphs.push_back(r->id + ": the recording has no activations; no map figures.");
        continue;
      }
      if (w == nullptr) {
        loss.paragraphs.push_back(r->id + ": world " + r->world + " could not be loaded.");
        continue;
      }
      if (is_boundary_cells(t.cells.empty() ? r->cells : t.cells)) {
        traj.figures.push_back(
            {save(figures::allocentric(*w, t, "N/S/E/W cells, " + who), "allocentric_" + tag),
             who + ": cells looking North, South, East, West in the world frame"});
      }
      loss.figures.push_back(
          {save(figures::loss_map(*w, t, "Loss along the trajectory, " + who), "lossmap_" + tag),
           who + ": each camera frame's MSE at the robot's position"});
      if ((t.cells.empty() ? r->cells : t.cells) == "g24") {
        any_g24 = true;
        std::vector<int> cells;
        for (int c : options_.grid_cells) {
          if (c >= 0 && c < 24) cells.push_back(c);
        }
        grid.figures.push_back(
            {save(figures::grid_cells(*w, t, cells, "Grid cells, " + who), "grid_" + tag),
             who + ": the grid-cell function over the floor, its values at the "
                   "visited points, and the CNN's predictions there"});
      }
      if (options_.camera_frames > 0 && is_boundary_cells(t.cells.empty() ? r->cells : t.cells)) {
        const auto snaps =
            read_snapshots((fs::path(dir_) / r->recording).string(), options_.camera_frames);
        cams.figures.push_back(
            {save(figures::camera_polar(snaps, "Camera and cells, " + who), "camera_" + tag),
             who + ": evenly spaced frames, predicted (blue) and laser target "
                   "(orange) cells"});
      }
    }
    if (shown.empty()) loss.paragraphs.push_back("No finished test runs in this experiment.");
    if (!any_g24) {
      grid.paragraphs.push_back(
          "No g24 (grid cell) variant was tested in this experiment, so there is no Figure 8.");
    }
    for (auto* s : {&traj, &loss, &grid, &cams}) page_.sections.push_back(std::move(*s));
  }

  void load_results() {
    results_ = load_or_compute_results(manifest_, dir_);
    if (results_.computed) {
      out_.notes.push_back(
          "results.json or results.md was missing: both computed from the runs and "
          "written to " +
          dir_);
    }
  }

  // The numbers are the analysis library's (results.json, as results.md shows them).
  void summary() {
    Section s;
    s.heading = "Test results per variant";
    if (results_.variants.empty()) {
      s.paragraphs.push_back("No finished test episodes in results.json.");
      page_.sections.push_back(std::move(s));
      return;
    }
    s.paragraphs.push_back(
        std::string("From results.json") +
        (results_.computed ? ", computed now from the runs (results.json or results.md was missing)"
                           : "") +
        ": contacts and distance sum over the episodes, MSEs are means over their frames; "
        "coverage and blocked time beside the laser baseline's in the same episodes; blocked "
        "ahead: the driving policy's decision on the predictions against the same decision on "
        "the laser's targets, per frame (definitions under Results below).");
    const auto table = [](const std::vector<analysis::GroupResult>& gs, bool per_group) {
      std::vector<std::string> head{"variant"};
      if (per_group) head.insert(head.end(), {"seed", "test world"});
      head.insert(
          head.end(),
          {"episodes", "collision-free", "distance (m)", "contacts", "contacts / 100 m", "coverage",
           "coverage / laser", "blocked", "blocked - laser (points)", "frames", "MSE", "cell 0 MSE",
           "front MSE", "mean-baseline MSE", "blocked ahead right", "false-open", "false-blocked"});
      std::vector<std::vector<std::string>> rows{head};
      for (const auto& g : gs) {
        std::vector<std::string> row{g.variant};
        if (per_group) row.insert(row.end(), {std::to_string(g.seed), g.world});
        // MSEs of no frames are not measured (the analysis leaves them 0).
        const auto mse = [&](double v) { return g.frames > 0 ? fmt(v, 4) : std::string("-"); };
        // Fractions as percentages; absent (NaN, e.g. an older results.json) as "-".
        const auto percent = [](double v) {
          return std::isfinite(v) ? fmt(100 * v, 1) + "%" : "-";
        };
        const auto points = [](double v) {
          return std::isfinite(v) ? (v >= 0 ? "+" : "") + fmt(100 * v, 1) : std::string("-");
        };
        const bool decided = g.blocked_ahead.frames > 0;
        const auto ahead = [&](double v) { return decided ? percent(v) : std::string("-"); };
        row.insert(
            row.end(),
            {std::to_string(g.episodes),
             std::to_string(g.collision_free) + "/" + std::to_string(g.episodes) + " (" +
                 fmt(g.collision_free_fraction, 2) + ")",
             fmt(g.distance_m, 1), std::to_string(g.contacts),
             std::isinf(g.contacts_per_100m) ? "inf (no distance)" : fmt(g.contacts_per_100m, 2),
             percent(g.coverage), fmt(g.coverage_vs_laser, 2), percent(g.blocked_fraction),
             points(g.blocked_vs_laser), std::to_string(g.frames), mse(g.mse), mse(g.cell0_mse),
             mse(g.front_mse), mse(g.baseline_mean_mse), ahead(g.blocked_ahead_rates.right),
             ahead(g.blocked_ahead_rates.false_open), ahead(g.blocked_ahead_rates.false_blocked)});
        rows.push_back(std::move(row));
      }
      return html_table(rows);
    };
    s.html = table(results_.variants, false) + "<p>Per variant, seed and test world:</p>\n" +
             table(results_.groups, true);
    s.figures.push_back(
        {save(figures::variant_bars(results_.variants, "Test results per variant"), "variants"),
         "per variant over all seeds and test worlds: contacts per 100 m driven; "
         "MSE per frame of all cells, of the front cells and of the per-cell-mean "
         "baseline; fraction of episodes without a contact"});
    page_.sections.push_back(std::move(s));
  }

  void results_section() {
    Section s;
    s.heading = "Results (results.md)";
    const fs::path md = fs::path(dir_) / "results.md";
    std::ifstream f(md);
    if (f) {
      std::stringstream b;
      b << f.rdbuf();
      s.html = markdown_to_html(b.str());
    } else {
      s.paragraphs.push_back(md.string() + " not found.");
    }
    page_.sections.push_back(std::move(s));
  }

  void skipped_section() {
    Section s;
    s.heading = "Runs not shown";
    if (skipped_.empty()) {
      s.paragraphs.push_back("Every run finished and is included.");
    } else {
      std::vector<std::vector<std::string>> rows{{"run", "status", "why"}};
      for (const auto& k : skipped_) rows.push_back(k);
      s.html = html_table(rows);
    }
    page_.sections.push_back(std::move(s));
  }

  std::string dir_, out_dir_;
  ReportOptions options_;
  analysis::Manifest manifest_;
  std::map<std::string, std::unique_ptr<Track>> tracks_;
  std::map<std::string, std::unique_ptr<sim::World>> worlds_;
  ResultTables results_;
  std::vector<std::vector<std::string>> skipped_;
  Page page_;
  ReportOutput out_;
};

}  // namespace

ReportOutput write_report(const std::string& experiment_dir, const ReportOptions& options) {
  return Builder(experiment_dir, options).run();
}

}  // namespace bcnav::tools::report
