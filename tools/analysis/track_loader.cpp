// load_track: one run's MCAP recording (through the replay core, the same reader and CDR
// decoding bcnav-replay uses) and its controller event log, turned into a Track.
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <type_traits>

#include "bcnav_msgs/ActivationsPubSubTypes.h"
#include "bcnav_msgs/ContactPubSubTypes.h"
#include "bcnav_msgs/DriveCommandPubSubTypes.h"
#include "bcnav_msgs/Pose2DPubSubTypes.h"
#include "bcnav_msgs/SimTickPubSubTypes.h"
#include "hal/replay/cdr_decode.hpp"
#include "hal/replay/mcap_source.hpp"
#include "tools/analysis/track.hpp"

namespace bcnav::tools::analysis {
namespace {

const char* cells_name(std::uint8_t cells) {
  switch (cells) {
    case msg::CELLS_B8:
      return "b8";
    case msg::CELLS_B12:
      return "b12";
    case msg::CELLS_B24:
      return "b24";
    case msg::CELLS_G24:
      return "g24";
    case msg::CELLS_HD12:
      return "hd12";
    default:
      return "";
  }
}

// Samples as read, stamped in ns; made relative once the first tick is known (the clock may
// not be the first message in the file).
struct Raw {
  std::optional<std::int64_t> first_tick_ns, last_tick_ns;
  std::vector<std::pair<std::int64_t, PoseSample>> poses;
  std::vector<std::pair<std::int64_t, DriveSample>> drives;
  std::vector<std::pair<std::int64_t, ContactEvent>> contacts;
  std::vector<std::pair<std::int64_t, FrameSample>> frames;
  std::uint8_t cells = 0;
  int cell_count = 0;
};

void read_recording(const std::string& path, Raw& raw, std::vector<std::string>& damage) {
  if (!std::filesystem::exists(path)) {
    throw std::runtime_error("recording " + path + ": no such file");
  }
  try {
    hal::replay::McapSource source(path);
    msg::Pose2DPubSubType pose_type;
    msg::DriveCommandPubSubType drive_type;
    msg::ContactPubSubType contact_type;
    msg::ActivationsPubSubType act_type;
    msg::SimTickPubSubType tick_type;
    msg::Pose2D pose;
    msg::DriveCommand drive;
    msg::Contact contact;
    msg::Activations act;
    msg::SimTick tick;
    source.read([&](const hal::replay::RecordedMessage& m) {
      // One undecodable message is damage, not the end of the run: the rest is still usable.
      try {
        if (m.topic == "bcnav/pose") {
          hal::replay::decode_cdr(pose_type, path, m, pose);
          PoseSample p;
          p.x_m = pose.x_m();
          p.y_m = pose.y_m();
          p.yaw_rad = pose.yaw_rad();
          p.forward_mps = pose.forward_mps();
          raw.poses.emplace_back(pose.header().stamp_ns(), p);
        } else if (m.topic == "bcnav/drive") {
          hal::replay::decode_cdr(drive_type, path, m, drive);
          DriveSample d;
          d.linear_mps = drive.linear_mps();
          d.angular_rps = drive.angular_rps();
          d.stop = (drive.flags() & msg::DRIVE_FLAG_STOP) != 0;
          raw.drives.emplace_back(drive.header().stamp_ns(), d);
        } else if (m.topic == "bcnav/contact") {
          hal::replay::decode_cdr(contact_type, path, m, contact);
          if (contact.phase() == msg::CONTACT_BEGIN) {  // ongoing/end samples are the same contact
            ContactEvent c;
            c.x_m = contact.point_x_m();
            c.y_m = contact.point_y_m();
            c.surface_id = contact.surface_id();
            raw.contacts.emplace_back(contact.header().stamp_ns(), c);
          }
        } else if (m.topic == "bcnav/activations") {
          hal::replay::decode_cdr(act_type, path, m, act);
          FrameSample f;
          f.count = std::min<int>(act.count(), kMaxCells);
          for (int i = 0; i < kMaxCells; ++i) {
            f.predicted[static_cast<std::size_t>(i)] = act.predicted()[static_cast<std::size_t>(i)];
            f.target[static_cast<std::size_t>(i)] = act.target()[static_cast<std::size_t>(i)];
          }
          f.loss = act.loss();
          if (raw.cells == 0) {
            raw.cells = act.cells();
            raw.cell_count = f.count;
          }
          raw.frames.emplace_back(act.header().stamp_ns(), f);
        } else if (m.topic == "bcnav/clock") {
          hal::replay::decode_cdr(tick_type, path, m, tick);
          const std::int64_t s = tick.header().stamp_ns();
          if (!raw.first_tick_ns || s < *raw.first_tick_ns) raw.first_tick_ns = s;
          if (!raw.last_tick_ns || s > *raw.last_tick_ns) raw.last_tick_ns = s;
        }
      } catch (const hal::replay::ReplayError& e) {
        damage.emplace_back(e.what());
      }
      return true;
    });
    for (const hal::replay::SourceDamage& d : source.damage()) {
      damage.push_back("recording " + path + ": at byte " + std::to_string(d.offset) + ": " +
                       d.what);
    }
  } catch (const hal::replay::ReplayError& e) {
    // The replay core's messages already name the file.
    throw std::runtime_error(e.what());
  }
}

// Nearest pose by stamp (poses sorted by stamp); -1 when there is none.
std::ptrdiff_t nearest_pose(const std::vector<std::pair<std::int64_t, PoseSample>>& poses,
                            std::int64_t stamp) {
  if (poses.empty()) return -1;
  auto it = std::lower_bound(poses.begin(), poses.end(), stamp,
                             [](const auto& p, std::int64_t s) { return p.first < s; });
  if (it == poses.end()) return static_cast<std::ptrdiff_t>(poses.size()) - 1;
  if (it != poses.begin() && stamp - std::prev(it)->first <= it->first - stamp) --it;
  return it - poses.begin();
}

// The event log: "kind,stamp_ns,tick,v0,v1,v2,v3,\"text\"". The text is last and quoted, so
// only the first seven fields are split on commas.
template <class T>
T parse_number(std::string_view field, const std::string& path, int line, const char* name) {
  T value{};
  if constexpr (std::is_floating_point_v<T>) {
    // from_chars for double is in libstdc++ 11+, but strtod also takes "nan"/"inf" as %.17g
    // prints them.
    std::string s(field);
    char* stop = nullptr;
    value = std::strtod(s.c_str(), &stop);
    if (s.empty() || stop != s.c_str() + s.size()) {
      throw std::runtime_error("event log " + path + ": line " + std::to_string(line) + ": " +
                               name + " is not a number: '" + s + "'");
    }
  } else {
    const char* end = field.data() + field.size();
    auto [p, ec] = std::from_chars(field.data(), end, value);
    if (ec != std::errc() || p != end) {
      throw std::runtime_error("event log " + path + ": line " + std::to_string(line) + ": " +
                               name + " is not an integer: '" + std::string(field) + "'");
    }
  }
  return value;
}

struct LogRow {
  std::string kind;
  std::int64_t stamp_ns = 0;
  std::array<double, 4> v{};
};

void read_event_log(const std::string& path, std::int64_t t0_ns, Track& track) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("event log " + path + ": cannot open");
  std::string text;
  int line_no = 0;
  int intervention_rows = 0;
  double last_intervention_v0 = 0;
  while (std::getline(in, text)) {
    ++line_no;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (line_no == 1) {
      if (text.rfind("kind,stamp_ns,tick,v0", 0) != 0) {
        throw std::runtime_error("event log " + path +
                                 ": line 1: not a bcnav event log header (expected "
                                 "'kind,stamp_ns,tick,v0,v1,v2,v3,text', got '" +
                                 text.substr(0, 60) + "')");
      }
      continue;
    }
    if (text.empty()) continue;
    std::array<std::string_view, 7> f;
    std::string_view rest(text);
    for (std::size_t i = 0; i < f.size(); ++i) {
      const auto comma = rest.find(',');
      if (comma == std::string_view::npos) {
        if (i + 1 == f.size()) {  // no text column: tolerated
          f[i] = rest;
          rest = {};
          continue;
        }
        throw std::runtime_error("event log " + path + ": line " + std::to_string(line_no) + ": " +
                                 std::to_string(i + 1) +
                                 " fields, expected 8 (kind,stamp_ns,tick,v0,v1,v2,v3,text)");
      }
      f[i] = rest.substr(0, comma);
      rest = rest.substr(comma + 1);
    }
    LogRow row;
    row.kind = std::string(f[0]);
    // Only the rows the analysis uses are parsed in full; the others (drive, failsafe) are
    // still checked for the number of fields above, so a truncated file is noticed.
    if (row.kind != "train" && row.kind != "intervention" && row.kind != "contact") {
      if (row.kind != "drive" && row.kind != "failsafe") {
        throw std::runtime_error("event log " + path + ": line " + std::to_string(line_no) +
                                 ": unknown row kind '" + row.kind + "'");
      }
      continue;
    }
    row.stamp_ns = parse_number<std::int64_t>(f[1], path, line_no, "stamp_ns");
    static constexpr const char* kNames[4] = {"v0", "v1", "v2", "v3"};
    for (std::size_t i = 0; i < 4; ++i) {
      row.v[i] = parse_number<double>(f[3 + i], path, line_no, kNames[i]);
    }
    const double t_s = static_cast<double>(row.stamp_ns - t0_ns) * 1e-9;
    if (row.kind == "train") {
      TrainSample s;
      s.t_s = t_s;
      s.loss = row.v[0];
      s.samples = row.v[1] > 0 ? static_cast<std::uint64_t>(row.v[1]) : 0;
      s.untrained_loss = row.v[3];
      track.training.push_back(s);
    } else if (row.kind == "intervention") {
      ++intervention_rows;
      last_intervention_v0 = row.v[0];
      track.intervention_times_s.push_back(t_s);
    } else {
      track.logged_contacts = static_cast<int>(row.v[0]);
    }
  }
  if (line_no == 0) throw std::runtime_error("event log " + path + ": empty (no header line)");
  // The rows carry the running count; a dropped row (ring full) still leaves the last count
  // right, and the number of rows is the floor when the counts are missing.
  track.interventions = std::max(intervention_rows, static_cast<int>(last_intervention_v0));
}

}  // namespace

Track load_track(const std::string& recording, const std::string& event_log) {
  Track track;
  track.recording = recording;
  track.event_log = event_log;
  Raw raw;
  read_recording(recording, raw, track.damage);
  if (raw.poses.empty()) {
    throw std::runtime_error("recording " + recording +
                             ": no bcnav/pose message (not a run recording, or recorded before "
                             "the simulation started)");
  }
  auto by_stamp = [](const auto& a, const auto& b) { return a.first < b.first; };
  std::stable_sort(raw.poses.begin(), raw.poses.end(), by_stamp);
  std::stable_sort(raw.drives.begin(), raw.drives.end(), by_stamp);
  std::stable_sort(raw.contacts.begin(), raw.contacts.end(), by_stamp);
  std::stable_sort(raw.frames.begin(), raw.frames.end(), by_stamp);

  // Time zero: the first tick of the simulation clock, or the first pose without a clock.
  const std::int64_t t0 = raw.first_tick_ns ? std::min(*raw.first_tick_ns, raw.poses.front().first)
                                            : raw.poses.front().first;
  const std::int64_t t_end = raw.last_tick_ns ? std::max(*raw.last_tick_ns, raw.poses.back().first)
                                              : raw.poses.back().first;
  track.t0_ns = t0;
  track.duration_s = static_cast<double>(t_end - t0) * 1e-9;
  auto rel = [t0](std::int64_t s) { return static_cast<double>(s - t0) * 1e-9; };

  for (auto& [s, p] : raw.poses) {
    p.t_s = rel(s);
    track.poses.push_back(p);
  }
  for (auto& [s, d] : raw.drives) {
    d.t_s = rel(s);
    track.drives.push_back(d);
  }
  for (auto& [s, c] : raw.contacts) {
    c.t_s = rel(s);
    track.contacts.push_back(c);
  }
  for (auto& [s, f] : raw.frames) {
    f.t_s = rel(s);
    const std::ptrdiff_t k = nearest_pose(raw.poses, s);
    if (k >= 0) {
      const PoseSample& p = raw.poses[static_cast<std::size_t>(k)].second;
      f.x_m = p.x_m;
      f.y_m = p.y_m;
      f.yaw_rad = p.yaw_rad;
    }
    track.frames.push_back(f);
  }
  track.cells = cells_name(raw.cells);
  track.cell_count = raw.cell_count;
  if (!event_log.empty()) read_event_log(event_log, t0, track);
  return track;
}

}  // namespace bcnav::tools::analysis
