#include "report/results_file.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string_view>

namespace bcnav::tools::report {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

double number(const json& g, const char* key) {
  const json& v = g.at(key);
  if (v.is_null()) {
    return std::string_view(key) == "contacts_per_100m" ? std::numeric_limits<double>::infinity()
                                                        : std::numeric_limits<double>::quiet_NaN();
  }
  return v.get<double>();
}

analysis::GroupResult group_from_json(const json& g) {
  analysis::GroupResult r;
  r.variant = g.at("variant").get<std::string>();
  r.seed = g.at("seed").get<std::uint64_t>();
  r.world = g.at("world").get<std::string>();
  r.episodes = g.at("episodes").get<int>();
  r.collision_free = g.at("collision_free").get<int>();
  r.collision_free_fraction = number(g, "collision_free_fraction");
  r.frames = g.at("frames").get<int>();
  r.mse = number(g, "mse");
  r.front_mse = number(g, "front_mse");
  r.baseline_mean_mse = number(g, "baseline_mean_mse");
  for (const json& c : g.at("per_cell_mse")) {
    r.per_cell_mse.push_back(c.is_null() ? std::numeric_limits<double>::quiet_NaN()
                                         : c.get<double>());
  }
  r.contacts = g.at("contacts").get<int>();
  r.distance_m = number(g, "distance_m");
  r.contacts_per_100m = number(g, "contacts_per_100m");
  r.interventions = g.at("interventions").get<int>();
  r.duration_s = number(g, "duration_s");
  r.blocked_s = number(g, "blocked_s");
  r.blocked_fraction = number(g, "blocked_fraction");
  r.coverage = number(g, "coverage");
  return r;
}

}  // namespace

ResultTables read_result_tables(const std::string& results_json) {
  std::ifstream f(results_json);
  if (!f) throw std::runtime_error(results_json + ": cannot open");
  try {
    const json j = json::parse(f);
    ResultTables t;
    for (const json& g : j.at("variants")) t.variants.push_back(group_from_json(g));
    for (const json& g : j.at("groups")) t.groups.push_back(group_from_json(g));
    return t;
  } catch (const json::exception& e) {
    throw std::runtime_error(results_json + ": " + e.what());
  }
}

ResultTables load_or_compute_results(const analysis::Manifest& m, const std::string& dir) {
  const fs::path json_path = fs::path(dir) / "results.json";
  if (fs::exists(json_path) && fs::exists(fs::path(dir) / "results.md")) {
    return read_result_tables(json_path.string());
  }
  analysis::Results r = analysis::compute_results(m, dir);
  analysis::write_results(r, dir);
  return {std::move(r.variants), std::move(r.groups), true};
}

}  // namespace bcnav::tools::report
