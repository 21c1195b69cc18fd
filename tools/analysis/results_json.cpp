// results.json: its codec (every field of Results, one writer and one reader, the rule for
// doubles that JSON cannot hold), read_results, and write_results, which writes it beside
// results.md (format_results_markdown, results_tables.cpp).
#include <cmath>
#include <concepts>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string_view>
#include <type_traits>

#include "tools/analysis/json_file.hpp"
#include "tools/analysis/results.hpp"

namespace bcnav::tools::analysis {

namespace fs = std::filesystem;
using nlohmann::json;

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

}  // namespace

void write_results(const Results& r, const std::string& experiment_dir) {
  write_file((fs::path(experiment_dir) / "results.json").string(), json(r).dump(2) + "\n");
  write_file((fs::path(experiment_dir) / "results.md").string(), format_results_markdown(r));
}

Results read_results(const std::string& results_json) {
  return read_json_file<Results>(results_json, "results file");
}

}  // namespace bcnav::tools::analysis
