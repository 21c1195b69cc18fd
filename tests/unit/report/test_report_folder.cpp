// bcnav-report's work on a small synthetic experiment folder: a room world, one training run,
// b8 and g24 test runs (with camera frames) and a failed run, written as bcnav-experiment and
// bcnav-record would. Every figure must be a PNG and the page must reference them all, name the
// failed run, and bad input must fail with the file's name. The page's numbers are the analysis
// library's: results.json/.md are written when missing and read back, never recomputed, when
// present.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>
#include <vector>

#include "firmware_like/cells/place.hpp"
#include "tests/support/synthetic_experiment.hpp"
#include "tests/support/synthetic_run.hpp"
#include "tools/analysis/manifest.hpp"
#include "tools/report/report.hpp"

namespace bcnav::tools::report {
namespace {

namespace fs = std::filesystem;

// A recording of a robot circling the room's centre: pose and drive every 50 ms, a camera
// frame (a 32x32 gradient) and its activations every 100 ms.
void write_run(const std::string& path, std::uint8_t cells, int count, double seconds) {
  test::McapRun run(path);
  std::vector<std::uint8_t> image(32 * 96);
  for (int k = 0; k * 0.05 <= seconds; ++k) {
    const double t = k * 0.05, a = t * 0.8;
    const double x = 2 + 1.2 * std::cos(a), y = 2 + 1.2 * std::sin(a), yaw = a + M_PI / 2;
    run.tick(t);
    run.pose(t, x, y, yaw, 1.0);
    if (k % 2 == 0) {
      for (std::size_t i = 0; i < image.size(); ++i)
        image[i] = static_cast<std::uint8_t>(i + static_cast<std::size_t>(k));
      run.camera(t, 32, 32, image);
      std::array<float, 24> g{};
      fw::cells::grid_cells(x, y, g);
      std::vector<float> predicted(static_cast<std::size_t>(count));
      std::vector<float> target(predicted.size());
      float loss = 0;
      for (std::size_t c = 0; c < target.size(); ++c) {
        target[c] = cells == msg::CELLS_G24
                        ? g[c]
                        : static_cast<float>(0.5 + 0.5 * std::cos(a + static_cast<double>(c)));
        predicted[c] = 0.8f * target[c] + 0.1f;
        loss += std::pow(0.2f * target[c] - 0.1f, 2.0f) / static_cast<float>(count);
      }
      run.activations(t, cells, predicted, target, loss);
    }
    run.drive(t, 1.0, 0.8);
  }
}

// Training losses every 100 ms, as the controller logs them.
void write_event_log(const std::string& path, int samples) {
  test::EventLogWriter log(path);
  for (int i = 0; i < samples; ++i) {
    log.row("train", 0.1 * i, 0.02 + 0.2 / (1 + i), i + 1, 0.3,
            std::numeric_limits<double>::quiet_NaN());
  }
}

// The synthetic experiment: b8 trained and tested, g24 tested, b12 failed, in "report_room".
class ReportFolder : public test::SyntheticExperiment {
 protected:
  ReportFolder() : SyntheticExperiment("report", "report_room") {
    m_.train_worlds = {"room.yaml"};
    m_.variants = {"b8", "g24"};
    add("b8/seed1/train/c1-w1", "b8", "train", 1, msg::CELLS_B8, 8);
    add("b8/seed1/test/room-e0", "b8", "test", 0, msg::CELLS_B8, 8);
    add("g24/seed1/test/room-e0", "g24", "test", 0, msg::CELLS_G24, 24);
    add_run("b12/seed1/test/room-e0", "b12", "test", 0, "failed").error =
        "controller exited with status 3 <stderr>";
    write_manifest();
  }
  // A finished run with its recording and event log.
  void add(const std::string& id, const std::string& variant, const std::string& phase, int cycle,
           std::uint8_t cells, int count) {
    const analysis::RunEntry& r = add_run(id, variant, phase, cycle);
    write_run(recording_path(r), cells, count, 6.0);
    write_event_log(event_log_path(r), phase == "train" ? 60 : 0);
  }

  static std::string slurp(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), {}};
  }
};

TEST_F(ReportFolder, WritesPngFiguresAndAPageThatReferencesThem) {
  const ReportOutput out = write_report(dir_.string());
  EXPECT_EQ(out.html_path, (dir_ / "report" / "index.html").string());
  // loss, allocentric, loss map, camera for b8; loss map and grid for g24; the variant bars.
  EXPECT_EQ(out.figures.size(), 7u);
  const std::string html = slurp(out.html_path);
  const std::string png_signature("\x89PNG\r\n\x1a\n", 8);
  for (const auto& f : out.figures) {
    EXPECT_EQ(slurp(f).substr(0, 8), png_signature) << f;
    const std::string name = fs::path(f).filename().string();
    EXPECT_NE(html.find("src=\"" + name + "\""), std::string::npos) << name;
  }
  for (const char* stem : {"loss_b8_seed1", "allocentric_b8_report_room", "lossmap_g24_report_room",
                           "grid_g24_report_room", "camera_b8_report_room", "variants"}) {
    EXPECT_TRUE(fs::exists(dir_ / "report" / (std::string(stem) + ".png"))) << stem;
  }
  // The failed run is named, its error escaped.
  EXPECT_NE(html.find("b12/seed1/test/room-e0"), std::string::npos);
  EXPECT_NE(html.find("status 3 &lt;stderr&gt;"), std::string::npos);
  // The folder had no results: they were computed and written, and the page shows them.
  ASSERT_TRUE(fs::exists(dir_ / "results.json"));
  ASSERT_TRUE(fs::exists(dir_ / "results.md"));
  const auto results = nlohmann::json::parse(slurp(dir_ / "results.json"));
  ASSERT_EQ(results.at("variants").size(), 2u);
  EXPECT_EQ(results["variants"][0]["variant"], "b8");
  EXPECT_EQ(results["variants"][0]["episodes"], 1);
  EXPECT_EQ(results["variants"][1]["variant"], "g24");
  EXPECT_NE(slurp(dir_ / "results.md").find("| b8 |"), std::string::npos);
  EXPECT_NE(html.find("Per variant, seed and test world"), std::string::npos);
  // The navigation columns, in the page's table.
  for (const char* column : {"<th>cell 0 MSE</th>", "<th>blocked ahead right</th>",
                             "<th>false-open</th>", "<th>false-blocked</th>",
                             "<th>coverage / laser</th>", "<th>blocked - laser (points)</th>"}) {
    EXPECT_NE(html.find(column), std::string::npos) << column;
  }
  bool noted = false;
  for (const auto& n : out.notes)
    noted = noted || n.find("results.json or results.md was missing") != std::string::npos;
  EXPECT_TRUE(noted);
}

TEST_F(ReportFolder, ExistingResultsAreTheSourceOfThePagesNumbers) {
  write_report(dir_.string());
  // Edit the written results: the page must show these, and must not rewrite either file.
  auto results = nlohmann::json::parse(slurp(dir_ / "results.json"));
  results["variants"][0]["mse"] = 0.4321;
  results["variants"][0]["contacts"] = 2;
  results["variants"][0]["contacts_per_100m"] = "inf";  // as written for +inf
  results["variants"][0]["cell0_mse"] = 0.0123;
  results["variants"][0]["blocked_ahead_frames"] = 40;
  results["variants"][0]["blocked_ahead_right_fraction"] = 0.875;
  results["variants"][0]["blocked_ahead_false_open_rate"] = 0.0625;
  results["variants"][0]["coverage_vs_laser"] = 0.4567;
  results["variants"][0]["blocked_vs_laser"] = 0.345;
  // g24's written before these measures existed: it still reads, and shows them absent.
  for (const char* k : {"cell0_mse", "blocked_ahead_frames", "blocked_ahead_right_fraction",
                        "coverage_vs_laser", "blocked_vs_laser"}) {
    results["variants"][1].erase(k);
  }
  const std::string edited = results.dump(2);
  std::ofstream(dir_ / "results.json", std::ios::trunc) << edited;
  const std::string md = slurp(dir_ / "results.md");
  const ReportOutput out = write_report(dir_.string());
  const std::string html = slurp(out.html_path);
  EXPECT_NE(html.find("<td>0.4321</td>"), std::string::npos);
  EXPECT_NE(html.find("inf (no distance)"), std::string::npos);
  for (const char* cell :
       {"<td>0.0123</td>", "<td>87.5%</td>", "<td>6.2%</td>", "<td>0.46</td>", "<td>+34.5</td>"}) {
    EXPECT_NE(html.find(cell), std::string::npos) << cell;
  }
  // The g24 row: its absent measures as "-", the rest as before.
  const std::size_t g24 = html.find("<td>g24</td>");
  ASSERT_NE(g24, std::string::npos);
  const std::string g24_row = html.substr(g24, html.find("</tr>", g24) - g24);
  EXPECT_NE(g24_row.find("<td>-</td>"), std::string::npos) << g24_row;
  EXPECT_EQ(slurp(dir_ / "results.json"), edited);
  EXPECT_EQ(slurp(dir_ / "results.md"), md);
  EXPECT_TRUE(fs::exists(dir_ / "report" / "variants.png"));
  for (const auto& n : out.notes) EXPECT_EQ(n.find("results.json"), std::string::npos) << n;

  // Without results.md both are computed again: the edit is gone.
  fs::remove(dir_ / "results.md");
  write_report(dir_.string());
  EXPECT_TRUE(fs::exists(dir_ / "results.md"));
  EXPECT_NE(nlohmann::json::parse(slurp(dir_ / "results.json"))["variants"][0]["mse"], 0.4321);
}

TEST_F(ReportFolder, CorruptResultsJsonNamesTheFile) {
  std::ofstream(dir_ / "results.json")
      << "{ \"variants\": [{\"variant\": \"b8\"}], \"groups\": [] }";
  std::ofstream(dir_ / "results.md") << "# Results\n";
  try {
    write_report(dir_.string());
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("results.json"), std::string::npos) << e.what();
  }
}

TEST_F(ReportFolder, WithoutG24ThePageSaysSo) {
  std::erase_if(m_.runs, [](const analysis::RunEntry& r) { return r.variant == "g24"; });
  write_manifest();
  const ReportOutput out = write_report(dir_.string());
  EXPECT_NE(slurp(out.html_path).find("No g24"), std::string::npos);
}

TEST_F(ReportFolder, MissingOrCorruptManifestNamesTheFile) {
  std::ofstream(dir_ / "experiment.json") << "{ not json";
  try {
    write_report(dir_.string());
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("experiment.json"), std::string::npos) << e.what();
  }
  fs::remove(dir_ / "experiment.json");
  EXPECT_THROW(write_report(dir_.string()), std::runtime_error);
}

TEST_F(ReportFolder, CorruptRecordingOfAFinishedRunNamesTheFile) {
  std::ofstream(dir_ / "b8/seed1/test/room-e0/run.mcap", std::ios::trunc) << "garbage";
  try {
    write_report(dir_.string());
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("room-e0/run.mcap"), std::string::npos) << e.what();
  }
  // Bad input fails before any results are written from it.
  EXPECT_FALSE(fs::exists(dir_ / "results.json"));
}

}  // namespace
}  // namespace bcnav::tools::report
