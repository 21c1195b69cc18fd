// One recording read once: scans, poses, camera frames and recorded targets collected by
// stamp, then each frame paired with the newest scan and pose at or before it and labelled
// (recording_samples.hpp).
#include "tools/train/recording_samples.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <memory>
#include <set>
#include <unordered_map>

#include "bcnav_msgs/ActivationsPubSubTypes.h"
#include "bcnav_msgs/CameraFramePubSubTypes.h"
#include "bcnav_msgs/LaserScanPubSubTypes.h"
#include "bcnav_msgs/Pose2DPubSubTypes.h"
#include "firmware_like/cells/cell_kind.hpp"
#include "firmware_like/control/input_monitor.hpp"
#include "hal/dds/convert.hpp"
#include "hal/replay/cdr_decode.hpp"
#include "hal/replay/mcap_source.hpp"
#include "tools/train/frame_resize.hpp"
#include "tools/train/input_error.hpp"

namespace bcnav::tools::train {
namespace {

struct StoredScan {
  std::int64_t stamp_ns = 0;
  float angle_min_rad = 0, angle_increment_rad = 0, range_max_m = 0;
  std::size_t first = 0;  // into the ranges pool
  std::size_t count = 0;
  bool valid = true;  // the input monitor found nothing wrong with it
};

struct StoredPose {
  std::int64_t stamp_ns = 0;
  double x_m = 0, y_m = 0, yaw_rad = 0;
  bool valid = true;
};

struct StoredFrame {
  std::int64_t stamp_ns = 0;
  std::size_t slot = 0;  // into the pixel pool, frame_bytes each
};

struct RecordedTarget {
  std::array<float, fw::cells::kMaxCellCount> target{};
};

// The newest element stamped at or before `stamp` (elements sorted by stamp); nullptr if none.
template <class T>
const T* newest_at_or_before(const std::vector<T>& sorted, std::int64_t stamp) {
  auto it = std::upper_bound(sorted.begin(), sorted.end(), stamp,
                             [](std::int64_t s, const T& e) { return s < e.stamp_ns; });
  if (it == sorted.begin()) return nullptr;
  return &*std::prev(it);
}

template <class T>
void sort_by_stamp(std::vector<T>& v) {
  std::stable_sort(v.begin(), v.end(),
                   [](const T& a, const T& b) { return a.stamp_ns < b.stamp_ns; });
}

std::string topic_list(const std::set<std::string>& topics) {
  if (topics.empty()) return "none";
  std::string s;
  for (const auto& t : topics) s += (s.empty() ? "" : ", ") + t;
  return s;
}

}  // namespace

RecordingStats add_recording_samples(hal::replay::MessageSource& source, const std::string& world,
                                     const SampleOptions& options, SampleSet& set) {
  const std::string& name = source.name();
  const int cells = fw::cells::cell_count(options.labels.kind);
  if (cells != set.cells()) {
    throw InputError("labels " + std::string(fw::cells::to_string(options.labels.kind)) + " have " +
                     std::to_string(cells) + " cells but the network has " +
                     std::to_string(set.cells()) + " outputs");
  }
  RecordingStats stats;
  stats.path = name;
  stats.world = world;
  const int side = set.side();
  const std::size_t frame_bytes = set.frame_bytes();

  std::vector<StoredScan> scans;
  std::vector<float> ranges;
  std::vector<StoredPose> poses;
  std::vector<StoredFrame> frames;
  std::vector<std::uint8_t> pixels;
  std::unordered_map<std::int64_t, RecordedTarget> recorded;
  std::set<std::int64_t> frame_stamps;
  std::set<std::string> topics;

  msg::LaserScanPubSubType scan_type;
  msg::Pose2DPubSubType pose_type;
  msg::CameraFramePubSubType camera_type;
  msg::ActivationsPubSubType act_type;
  auto scan_msg = std::make_unique<msg::LaserScan>();  // 5.8 KB
  auto scan_hal = std::make_unique<hal::ScanData>();
  auto camera_msg = std::make_unique<msg::CameraFrame>();  // 192 KiB: not on the stack
  msg::Pose2D pose_msg;
  hal::PoseData pose_hal;
  // The controller's own judgement of each sample (NaN, infinite, negative or absurd ranges,
  // ray count, geometry, non-finite poses): a sample it rejects gives no label.
  fw::control::InputMonitor monitor{fw::control::MonitorConfig{}};
  msg::Activations act_msg;
  const auto wire_cells = static_cast<std::uint8_t>(options.labels.kind);

  auto on_damage = [&](const std::string& what) {
    if (!options.allow_damage) {
      throw InputError(what + " (--allow-damage uses what is readable)");
    }
    stats.warnings.push_back(what);
  };

  try {
    source.read([&](const hal::replay::RecordedMessage& m) {
      topics.emplace(m.topic);
      try {
        if (m.topic == "bcnav/scan") {
          hal::replay::decode_cdr(scan_type, name, m, *scan_msg);
          hal::dds::to_hal(*scan_msg, *scan_hal);  // as the controller's DDS board does
          const fw::cells::ScanView view = fw::cells::view_of(*scan_hal);
          StoredScan s;
          s.stamp_ns = scan_hal->stamp_ns;
          s.angle_min_rad = view.angle_min_rad;
          s.angle_increment_rad = view.angle_increment_rad;
          s.range_max_m = view.range_max_m;
          s.first = ranges.size();
          s.count = view.ranges.size();
          monitor.check_scan(*scan_hal, true, scan_hal->stamp_ns);
          s.valid = monitor.fault(fw::control::Input::kScanner) == fw::control::Fault::kNone;
          ranges.insert(ranges.end(), view.ranges.begin(), view.ranges.end());
          scans.push_back(s);
        } else if (m.topic == "bcnav/pose") {
          hal::replay::decode_cdr(pose_type, name, m, pose_msg);
          hal::dds::to_hal(pose_msg, pose_hal);
          monitor.check_pose(pose_hal, true, pose_hal.stamp_ns);
          poses.push_back({pose_hal.stamp_ns, pose_hal.x_m, pose_hal.y_m, pose_hal.yaw_rad,
                           monitor.fault(fw::control::Input::kPose) == fw::control::Fault::kNone});
        } else if (m.topic == "bcnav/activations") {
          hal::replay::decode_cdr(act_type, name, m, act_msg);
          if (act_msg.cells() == wire_cells && act_msg.count() == cells) {
            RecordedTarget& t = recorded[act_msg.header().stamp_ns()];
            std::copy_n(act_msg.target().begin(), cells, t.target.begin());
          }
        } else if (m.topic == "bcnav/camera") {
          hal::replay::decode_cdr(camera_type, name, m, *camera_msg);
          const msg::CameraFrame& f = *camera_msg;
          const std::int64_t stamp = f.header().stamp_ns();
          auto where = [&] {
            return "recording " + name + ": topic bcnav/camera message #" +
                   std::to_string(m.index) + " (stamp " + std::to_string(stamp) + " ns): ";
          };
          if (f.encoding() != msg::ENCODING_RGB8) {
            throw InputError(where() + "encoding " + std::to_string(f.encoding()) +
                             ", the network takes RGB8 (" + std::to_string(msg::ENCODING_RGB8) +
                             ")");
          }
          const Rgb8View view{std::span<const std::uint8_t>(f.data().data(), f.data().size()),
                              f.width(), f.height(), f.step_bytes()};
          if (const std::string why = check_area_resize(view, side); !why.empty()) {
            throw InputError(where() + why);
          }
          if (stats.source_width == 0) {
            stats.source_width = f.width();
            stats.source_height = f.height();
          }
          if (!frame_stamps.insert(stamp).second) {
            ++stats.duplicate_frames;
            return true;
          }
          ++stats.camera_frames;
          stats.resized = stats.resized || f.width() != side || f.height() != side;
          const std::size_t slot = frames.size();
          pixels.resize(pixels.size() + frame_bytes);
          area_resize(view, side, std::span(pixels).subspan(slot * frame_bytes, frame_bytes));
          frames.push_back({stamp, slot});
        }
      } catch (const hal::replay::ReplayError& e) {
        on_damage(e.what());  // an undecodable message; its text names file, topic and index
      }
      return true;
    });
    for (const hal::replay::SourceDamage& d : source.damage()) {
      on_damage("recording " + name + ": damaged at byte offset " + std::to_string(d.offset) +
                ": " + d.what);
    }
  } catch (const hal::replay::ReplayError& e) {
    throw InputError(e.what());
  }

  const char* missing = frames.empty() && stats.duplicate_frames == 0 ? "bcnav/camera"
                        : scans.empty()                               ? "bcnav/scan"
                        : poses.empty()                               ? "bcnav/pose"
                                                                      : nullptr;
  if (missing != nullptr) {
    throw InputError("recording " + name + " has no " + missing +
                     " messages, which the labels need (topics in it: " + topic_list(topics) + ")");
  }

  sort_by_stamp(scans);
  sort_by_stamp(poses);
  sort_by_stamp(frames);
  const auto max_age_ns = static_cast<std::int64_t>(std::llround(options.max_age_s * 1e9));
  const std::int64_t period_ns =
      options.frame_rate_hz > 0
          ? static_cast<std::int64_t>(std::llround(1e9 / options.frame_rate_hz))
          : 0;
  const int world_index = set.world_index(world);
  std::array<float, fw::cells::kMaxCellCount> labels{};
  const auto label_span = std::span(labels.data(), static_cast<std::size_t>(cells));
  bool have_kept = false;
  std::int64_t last_kept = 0, first_kept = 0;
  for (const StoredFrame& f : frames) {
    const StoredScan* scan = newest_at_or_before(scans, f.stamp_ns);
    const StoredPose* pose = newest_at_or_before(poses, f.stamp_ns);
    if (scan == nullptr || pose == nullptr) {
      ++stats.skipped_no_input;
      continue;
    }
    if (f.stamp_ns - scan->stamp_ns > max_age_ns || f.stamp_ns - pose->stamp_ns > max_age_ns) {
      ++stats.skipped_stale;
      continue;
    }
    if (!scan->valid || !pose->valid) {
      ++stats.skipped_invalid_label;
      continue;
    }
    const fw::cells::ScanView view{std::span<const float>(ranges).subspan(scan->first, scan->count),
                                   scan->angle_min_rad, scan->angle_increment_rad,
                                   scan->range_max_m};
    if (!fw::cells::compute_labels(options.labels, view, pose->x_m, pose->y_m, pose->yaw_rad,
                                   label_span)) {
      ++stats.skipped_invalid_label;
      continue;
    }
    if (period_ns > 0 && have_kept && f.stamp_ns - last_kept < period_ns) {
      ++stats.skipped_rate;
      continue;
    }
    if (!have_kept) first_kept = f.stamp_ns;
    have_kept = true;
    last_kept = f.stamp_ns;
    if (const auto it = recorded.find(f.stamp_ns); it != recorded.end()) {
      bool compared = false, differs = false;
      for (int c = 0; c < cells; ++c) {
        const float r = it->second.target[static_cast<std::size_t>(c)];
        if (std::isnan(r)) continue;
        compared = true;
        differs = differs || std::fabs(r - labels[static_cast<std::size_t>(c)]) > 1e-5f;
      }
      stats.recorded_targets_compared += compared ? 1 : 0;
      stats.recorded_targets_differing += differs ? 1 : 0;
    }
    set.add(std::span<const std::uint8_t>(pixels).subspan(f.slot * frame_bytes, frame_bytes),
            label_span, world_index, static_cast<double>(f.stamp_ns) * 1e-9);
    ++stats.samples;
  }
  stats.span_s = have_kept ? static_cast<double>(last_kept - first_kept) * 1e-9 : 0.0;
  return stats;
}

RecordingStats add_recording_samples(const std::string& path, const std::string& world,
                                     const SampleOptions& options, SampleSet& set) {
  if (!std::filesystem::exists(path)) throw InputError("recording " + path + ": no such file");
  if (std::filesystem::is_directory(path)) {
    throw InputError("recording " + path + ": is a folder without experiment.json");
  }
  std::unique_ptr<hal::replay::McapSource> source;
  try {
    source = std::make_unique<hal::replay::McapSource>(path);
  } catch (const hal::replay::ReplayError& e) {
    throw InputError(e.what());
  }
  return add_recording_samples(*source, world, options, set);
}

}  // namespace bcnav::tools::train
