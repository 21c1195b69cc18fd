// A lossy, late wire (issue 15): bcnav-sim in real time with its fault injection - 0 %, 10 % and
// 30 % of the scan and camera samples dropped, and one run with a fifth of them held back longer
// than the staleness limit - against bcnav-controller in real time. In every case:
//  - the control loop keeps its rate (the controller's --stats: ticks and skipped cycles);
//  - the missing samples are counted: by seq gaps in the controller's own DDS board code (a
//    DdsBoard in this process, on the same wire), against what the simulation says it dropped,
//    and, when drops come in runs, by the controller's input monitor (stale episodes);
//  - it never drives on stale data: every drive command that is not a failsafe stop was
//    computed while a scan and a frame younger than their staleness limits were at hand, and
//    every failsafe stop is zero velocity;
// and the sample-to-command latency (a drive command's arrival on the wire minus the stamp of
// the scan, or frame, the controller had when it computed it) is printed per case, "[lossy-wire]"
// lines: median, p90, p99, max. Latency is never asserted on; the behaviour is.
//
// What the controller had is reconstructed from this process's readers on the same topics. For
// the latency: the newest sample to arrive before the command's stamp (the controller's tick
// time). For the stale check, conservatively: a command drove on stale data when no sample
// younger than the limit at the tick's time had arrived by the time the command itself did
// (plus kSkew: a reader of another process may see a sample a little later than the controller
// did). So a run of lost samples, or samples all late, is caught; a tick that might have had a
// fresh sample is given the benefit of the doubt.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "hal/common/monotonic.hpp"
#include "hal/dds/dds_board.hpp"
#include "idl/wire/endpoints.hpp"
#include "tests/support/programs.hpp"

namespace bcnav {
namespace {

using namespace std::chrono_literals;
using test::json_int;
using test::read_file;
using test::start_program;
using test::temp_path;
using tools::Child;

constexpr double kRateHz = 20.0;  // bcnav-sim's and bcnav-controller's default rate
constexpr std::int64_t kPeriodNs = 50'000'000;
constexpr double kControllerSeconds = 10.0;
// The controller's default staleness limits (--stale-scan 2, --stale-camera 4 periods).
constexpr std::int64_t kScanStaleNs = 2 * kPeriodNs;
constexpr std::int64_t kCameraStaleNs = 4 * kPeriodNs;
// How far apart two processes may see the same sample arrive.
constexpr std::int64_t kSkewNs = 10'000'000;

double json_number(const std::string& json, const std::string& key) {
  const std::regex re("\"" + key + "\": ([-+0-9.eE]+)");
  std::smatch m;
  if (!std::regex_search(json, m, re)) return std::nan("");
  return std::stod(m[1].str());
}

struct Arrival {
  std::int64_t at_ns = 0;     // CLOCK_MONOTONIC, this process
  std::int64_t stamp_ns = 0;  // the sample's stamp (the simulation's CLOCK_MONOTONIC)
  std::uint64_t seq = 0;
};

struct Drive {
  std::int64_t at_ns = 0;
  std::int64_t stamp_ns = 0;  // the controller's tick time
  double linear = 0.0;
  double angular = 0.0;
  bool stop = false;
};

// Readers on the sensor topics and the drive command: when each sample arrived, and its stamp.
class WireWatch {
 public:
  explicit WireWatch(int domain)
      : participant_(options(domain)),
        scan_(participant_, wire::TopicId::kScan,
              [this](const msg::LaserScan& s, const auto&) { add(scans_, s.header()); }),
        camera_(participant_, wire::TopicId::kCamera,
                [this](const msg::CameraFrame& f, const auto&) { add(frames_, f.header()); }),
        drive_(participant_, wire::TopicId::kDrive,
               [this](const msg::DriveCommand& c, const auto&) {
                 std::lock_guard lock(mutex_);
                 drives_.push_back({hal::monotonic_ns(), c.header().stamp_ns(), c.linear_mps(),
                                    c.angular_rps(), (c.flags() & msg::DRIVE_FLAG_STOP) != 0});
               }),
        status_(participant_, wire::TopicId::kStatus,
                [this](const msg::ControllerStatus& s, const auto&) {
                  std::lock_guard lock(mutex_);
                  if (s.failsafe_active()) last_reason_ = s.failsafe_reason();
                }) {}

  std::vector<Arrival> scans() const { return copy(scans_); }
  std::vector<Arrival> frames() const { return copy(frames_); }
  std::vector<Drive> drives() const {
    std::lock_guard lock(mutex_);
    return drives_;
  }
  std::string last_failsafe_reason() const {
    std::lock_guard lock(mutex_);
    return last_reason_;
  }

 private:
  static wire::ParticipantOptions options(int domain) {
    wire::ParticipantOptions o;
    o.domain = domain;
    o.name = "lossy-wire-watch";
    return o;
  }
  void add(std::vector<Arrival>& to, const msg::SampleHeader& h) {
    const std::int64_t now = hal::monotonic_ns();
    std::lock_guard lock(mutex_);
    to.push_back({now, h.stamp_ns(), h.seq()});
  }
  std::vector<Arrival> copy(const std::vector<Arrival>& v) const {
    std::lock_guard lock(mutex_);
    return v;
  }

  mutable std::mutex mutex_;
  std::vector<Arrival> scans_, frames_;
  std::vector<Drive> drives_;
  std::string last_reason_;
  wire::Participant participant_;
  wire::Reader<msg::LaserScanPubSubType> scan_;
  wire::Reader<msg::CameraFramePubSubType> camera_;
  wire::Reader<msg::DriveCommandPubSubType> drive_;
  wire::Reader<msg::ControllerStatusPubSubType> status_;
};

// Could the command of tick `d` have been computed from a sample at most `limit` old? Only if
// one that young had arrived by the time the command did.
bool fresh_at_hand(const std::vector<Arrival>& arrivals, const Drive& d, std::int64_t limit) {
  for (const Arrival& a : arrivals) {
    if (a.at_ns > d.at_ns + kSkewNs) break;
    if (d.stamp_ns - a.stamp_ns <= limit) return true;
  }
  return false;
}

// Samples that arrived with a seq not above the one before (the wire's order broken).
std::size_t out_of_order(const std::vector<Arrival>& arrivals) {
  std::size_t n = 0;
  for (std::size_t i = 1; i < arrivals.size(); ++i) n += arrivals[i].seq <= arrivals[i - 1].seq;
  return n;
}

// The one it most likely used: the newest to arrive before t (-1: none yet).
std::int64_t used_stamp(const std::vector<Arrival>& arrivals, std::int64_t t) {
  std::int64_t stamp = -1;
  for (const Arrival& a : arrivals) {
    if (a.at_ns > t) break;
    stamp = a.stamp_ns;
  }
  return stamp;
}

struct Distribution {
  std::size_t n = 0;
  double median_ms = 0, p90_ms = 0, p99_ms = 0, max_ms = 0;
};

Distribution distribution(std::vector<double> ms) {
  Distribution d;
  d.n = ms.size();
  if (ms.empty()) return d;
  std::sort(ms.begin(), ms.end());
  auto q = [&](double p) {  // nearest rank
    const auto rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(ms.size())));
    return ms[std::min(ms.size() - 1, rank == 0 ? 0 : rank - 1)];
  };
  d.median_ms = q(0.5);
  d.p90_ms = q(0.9);
  d.p99_ms = q(0.99);
  d.max_ms = ms.back();
  return d;
}

struct Fault {
  double drop = 0.0;
  double delay_ms = 0.0;
  double delay_fraction = 0.0;
};

struct Outcome {
  std::string controller_stats, sim_stats, controller_log, sim_log;
  hal::dds::DdsBoardStats board;  // the observer: the controller's board code on the same wire
  std::vector<Arrival> scans, frames;
  std::vector<Drive> drives;
  std::string last_failsafe_reason;  // the newest status that had the failsafe active
  // From the drive commands against the samples at hand:
  std::size_t driving = 0;               // commands that are not failsafe stops
  std::size_t stops = 0;                 // failsafe stops
  std::size_t stops_not_zero = 0;        // failsafe stops with a velocity
  std::size_t stale_driving = 0;         // drove although no fresh scan could have been at hand
  std::size_t stale_camera_driving = 0;  // ... or no fresh frame
  Distribution scan_latency, camera_latency;
};

std::string tag_of(const Fault& f) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "drop%02d_delay%d_%02d", static_cast<int>(f.drop * 100 + 0.5),
                static_cast<int>(f.delay_ms), static_cast<int>(f.delay_fraction * 100 + 0.5));
  return buf;
}

Outcome run(const Fault& fault, int domain_offset) {
  Outcome out;
  const int domain = test::test_domain(domain_offset);
  const std::string tag = tag_of(fault);
  const std::string cstats = temp_path(tag + "_controller.json");
  const std::string sstats = temp_path(tag + "_sim.json");
  out.controller_log = temp_path(tag + "_controller.log");
  out.sim_log = temp_path(tag + "_sim.log");

  hal::dds::DdsBoardOptions bo;
  bo.domain = domain;
  bo.lockstep = false;
  bo.participant_name = "lossy-wire-observer";
  hal::dds::DdsBoard observer(bo);
  WireWatch watch(domain);

  std::vector<std::string> sim_args{"--domain",      std::to_string(domain),
                                    "--clock",       "realtime",
                                    "--world",       "train_open_square",
                                    "--seed",        "3",
                                    "--print-every", "0",
                                    "--stats",       sstats,
                                    "--fault-drop",  std::to_string(fault.drop)};
  if (fault.delay_ms > 0) {
    sim_args.insert(sim_args.end(),
                    {"--fault-delay-ms", std::to_string(fault.delay_ms), "--fault-delay-fraction",
                     std::to_string(fault.delay_fraction)});
  }
  Child sim = start_program("bcnav-sim", sim_args, out.sim_log);
  // The watch must see the samples before the controller can drive on them.
  const auto until = std::chrono::steady_clock::now() + 30s;
  while ((watch.scans().empty() || watch.frames().empty()) &&
         std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_FALSE(watch.scans().empty()) << read_file(out.sim_log);
  {
    Child controller =
        start_program("bcnav-controller",
                      {"--domain", std::to_string(domain), "--clock", "realtime", "--duration",
                       std::to_string(kControllerSeconds), "--stats", cstats, "--print-every", "0"},
                      out.controller_log);
    EXPECT_EQ(controller.wait(120s), 0) << read_file(out.controller_log);
  }
  sim.signal(SIGTERM);
  EXPECT_EQ(sim.wait(30s), 0) << read_file(out.sim_log);
  out.board = observer.stats();
  observer.stop();
  out.controller_stats = read_file(cstats);
  out.sim_stats = read_file(sstats);
  out.scans = watch.scans();
  out.frames = watch.frames();
  out.drives = watch.drives();
  out.last_failsafe_reason = watch.last_failsafe_reason();

  std::vector<double> scan_ms, camera_ms;
  for (const Drive& d : out.drives) {
    if (d.stop) {
      ++out.stops;
      if (d.linear != 0.0 || d.angular != 0.0) ++out.stops_not_zero;
      continue;
    }
    ++out.driving;
    if (!fresh_at_hand(out.scans, d, kScanStaleNs)) ++out.stale_driving;
    if (!fresh_at_hand(out.frames, d, kCameraStaleNs)) ++out.stale_camera_driving;
    if (const std::int64_t s = used_stamp(out.scans, d.stamp_ns); s >= 0) {
      scan_ms.push_back(static_cast<double>(d.at_ns - s) * 1e-6);
    }
    if (const std::int64_t s = used_stamp(out.frames, d.stamp_ns); s >= 0) {
      camera_ms.push_back(static_cast<double>(d.at_ns - s) * 1e-6);
    }
  }
  out.scan_latency = distribution(scan_ms);
  out.camera_latency = distribution(camera_ms);

  const long long ticks = json_int(out.controller_stats, "ticks");
  const double wall_s = json_number(out.controller_stats, "wall_s");
  const auto scan_gaps = out.board.seq_gaps[hal::dds::index(hal::dds::SensorTopic::kScan)];
  const auto camera_gaps = out.board.seq_gaps[hal::dds::index(hal::dds::SensorTopic::kCamera)];
  auto print = [](const char* what, const Distribution& d) {
    std::printf(
        "[lossy-wire]   %s-to-command latency over %zu driving commands: median %.1f ms, p90 "
        "%.1f ms, p99 %.1f ms, max %.1f ms\n",
        what, d.n, d.median_ms, d.p90_ms, d.p99_ms, d.max_ms);
  };
  std::printf(
      "[lossy-wire] drop %.0f%%, delay %.0f%% by %.0f ms: %lld ticks in %.2f s (%.1f /s, %lld "
      "skipped); seq gaps seen: scan %llu (sim dropped %lld), camera %llu (sim dropped %lld); "
      "failsafe %lld times / %lld ticks, scanner stale %lld, camera stale %lld; %zu of %zu "
      "commands drove; out of order at this reader: scan %zu, camera %zu\n",
      fault.drop * 100, fault.delay_fraction * 100, fault.delay_ms, ticks, wall_s,
      wall_s > 0 ? static_cast<double>(ticks) / wall_s : 0.0,
      json_int(out.controller_stats, "skipped_cycles"), static_cast<unsigned long long>(scan_gaps),
      json_int(out.sim_stats, "scans_dropped"), static_cast<unsigned long long>(camera_gaps),
      json_int(out.sim_stats, "frames_dropped"), json_int(out.controller_stats, "failsafe_events"),
      json_int(out.controller_stats, "failsafe_ticks"),
      std::max(0LL, json_int(out.controller_stats, "scanner: stale")),
      std::max(0LL, json_int(out.controller_stats, "camera: stale")), out.driving,
      out.drives.size(), out_of_order(out.scans), out_of_order(out.frames));
  print("scan", out.scan_latency);
  print("frame", out.camera_latency);
  std::fflush(stdout);
  return out;
}

// What every case must show, whatever the faults.
void expect_sound(const Outcome& o, const Fault& f) {
  const std::string& cs = o.controller_stats;
  const std::string context = cs + "\n" + read_file(o.controller_log) + "\n" + o.sim_stats;
  // The loop keeps its rate: 10 s of wall time at 20 Hz, every period run or counted as
  // skipped (absolute deadlines: a late tick never shifts the ones after it), and most of them
  // run (wide: the 2-core machine is shared, and a loaded one skips cycles whatever the wire).
  const long long ticks = json_int(cs, "ticks");
  const long long skipped = json_int(cs, "skipped_cycles");
  EXPECT_EQ(ticks + skipped, static_cast<long long>(kControllerSeconds * kRateHz)) << context;
  EXPECT_NEAR(json_number(cs, "wall_s"), kControllerSeconds, 1.0) << context;
  EXPECT_GE(ticks, static_cast<long long>(0.7 * kControllerSeconds * kRateHz)) << context;

  // The wire was watched, and the controller answered.
  ASSERT_GT(o.scans.size(), 50u) << context;
  ASSERT_GT(static_cast<double>(o.drives.size()), 0.5 * static_cast<double>(ticks)) << context;

  // Never on stale data: every command that drove had a fresh scan and a fresh frame at hand;
  // every failsafe stop is a stop.
  EXPECT_EQ(o.stale_driving, 0u) << context;
  EXPECT_EQ(o.stale_camera_driving, 0u) << context;
  EXPECT_EQ(o.stops_not_zero, 0u) << context;

  // Every write the simulation attempted went out. (A reliable writer that blocks, seen once
  // on the camera of a heavily loaded machine, fails writes; each consumes its seq, so the gap
  // counts below would then be the wire's as well as the fault injection's.)
  EXPECT_EQ(json_int(o.sim_stats, "failed_writes"), 0) << o.sim_stats;

  // The simulation dropped what it was asked to (its own count, seeded), and the controller's
  // board counted the holes by seq: never more than were made, most of them (a few fall before
  // the observer matched or after it stopped), none when nothing was dropped.
  const long long dropped_scans = json_int(o.sim_stats, "scans_dropped");
  const long long dropped_frames = json_int(o.sim_stats, "frames_dropped");
  ASSERT_GE(dropped_scans, 0) << o.sim_stats;
  ASSERT_GE(dropped_frames, 0) << o.sim_stats;
  const auto scan_gaps =
      static_cast<long long>(o.board.seq_gaps[hal::dds::index(hal::dds::SensorTopic::kScan)]);
  const auto camera_gaps =
      static_cast<long long>(o.board.seq_gaps[hal::dds::index(hal::dds::SensorTopic::kCamera)]);
  const auto scans_seen =
      static_cast<long long>(o.board.received[hal::dds::index(hal::dds::SensorTopic::kScan)]);
  const auto frames_seen =
      static_cast<long long>(o.board.received[hal::dds::index(hal::dds::SensorTopic::kCamera)]);
  EXPECT_LE(scan_gaps, dropped_scans) << o.sim_stats;
  EXPECT_LE(camera_gaps, dropped_frames) << o.sim_stats;
  if (f.drop == 0.0) {
    EXPECT_EQ(dropped_scans, 0) << o.sim_stats;
    EXPECT_EQ(scan_gaps, 0) << o.sim_stats;
    EXPECT_EQ(camera_gaps, 0) << o.sim_stats;
  } else {
    // The share of the stream the observer saw missing is the fraction asked for (binomial
    // over ~200 scans and ~100 frames: 4 standard deviations at 30 % are 0.13 and 0.18).
    const double scan_share =
        static_cast<double>(scan_gaps) / static_cast<double>(scan_gaps + scans_seen);
    const double camera_share =
        static_cast<double>(camera_gaps) / static_cast<double>(camera_gaps + frames_seen);
    EXPECT_NEAR(scan_share, f.drop, 0.13) << scan_gaps << " of " << scan_gaps + scans_seen;
    EXPECT_NEAR(camera_share, f.drop, 0.18) << camera_gaps << " of " << camera_gaps + frames_seen;
    EXPECT_GE(scan_gaps, dropped_scans * 3 / 4) << o.sim_stats;
    EXPECT_GE(camera_gaps, dropped_frames * 3 / 4) << o.sim_stats;
  }
  // A delayed sample is written late, never lost: no seq hole for it, none went backwards.
  EXPECT_EQ(o.board.seq_resets[hal::dds::index(hal::dds::SensorTopic::kScan)], 0u);
  EXPECT_EQ(o.board.seq_resets[hal::dds::index(hal::dds::SensorTopic::kCamera)], 0u);
}

long long stale_episodes(const Outcome& o) {
  return std::max(0LL, json_int(o.controller_stats, "scanner: stale")) +
         std::max(0LL, json_int(o.controller_stats, "camera: stale"));
}

TEST(LossyWire, NoLossTheControllerDrivesAndSeesNoGaps) {
  const Fault f{};
  const Outcome o = run(f, 71);
  expect_sound(o, f);
  // Nothing missing: after start-up the robot drives (the failsafe holds it until the first
  // samples are in, and for the odd sample late on a loaded machine).
  EXPECT_GT(o.driving, o.drives.size() / 2) << o.controller_stats;
}

TEST(LossyWire, TenPercentLostIsCountedAndTheLoopKeepsItsRate) {
  const Fault f{.drop = 0.1};
  const Outcome o = run(f, 72);
  expect_sound(o, f);
  EXPECT_GT(o.driving, o.drives.size() / 2) << o.controller_stats;
}

TEST(LossyWire, ThirtyPercentLostTripsTheFailsafeOnRunsOfLosses) {
  const Fault f{.drop = 0.3};
  const Outcome o = run(f, 73);
  expect_sound(o, f);
  // Drops come in runs at 30 % (a scan lost three times in a row is 2.7 % of ticks, a frame
  // twice 9 % of frames): the input monitor calls them stale and the failsafe stops the robot;
  // between them it drives.
  EXPECT_GE(stale_episodes(o), 1) << o.controller_stats;
  EXPECT_GE(json_int(o.controller_stats, "failsafe_events"), 2) << o.controller_stats;
  EXPECT_GT(o.driving, o.drives.size() / 4) << o.controller_stats;
}

TEST(LossyWire, SamplesLaterThanTheStalenessLimitStopTheRobotUntilFreshOnesCome) {
  // A fifth of the samples 300 ms late: beyond the scan's 100 ms and the camera's 200 ms limit.
  // Each arrives after fresher ones and is the newest the controller holds until the next.
  const Fault f{.delay_ms = 300, .delay_fraction = 0.2};
  const Outcome o = run(f, 74);
  expect_sound(o, f);
  const long long delayed = json_int(o.sim_stats, "scans_delayed");
  EXPECT_GE(delayed, 20) << o.sim_stats;  // about 0.2 x 200
  EXPECT_GE(json_int(o.sim_stats, "frames_delayed"), 8) << o.sim_stats;
  EXPECT_EQ(json_int(o.sim_stats, "released_early"), 0) << o.sim_stats;
  // Every late sample was seen (the observer counts them as received, not as gaps) and it
  // stopped the robot: stale episodes, failsafe stops, and driving again in between.
  EXPECT_GE(stale_episodes(o), delayed / 2) << o.controller_stats;
  EXPECT_GE(json_int(o.controller_stats, "failsafe_events"), delayed / 2) << o.controller_stats;
  EXPECT_GE(o.stops, static_cast<std::size_t>(delayed / 2)) << o.controller_stats;
  EXPECT_GT(o.driving, o.drives.size() / 4) << o.controller_stats;
  // Late samples arrived with their old stamps: some scan reached the watch 300 ms after it
  // was taken.
  std::int64_t worst = 0;
  for (const Arrival& a : o.scans) worst = std::max(worst, a.at_ns - a.stamp_ns);
  EXPECT_GE(worst, 290'000'000) << worst;
}

TEST(LossyWire, EverySampleLaterThanTheLimitTheRobotNeverMoves) {
  // Everything 300 ms late: the controller never holds a fresh sample, so it never drives, and
  // its status says why.
  const Fault f{.delay_ms = 300, .delay_fraction = 1.0};
  const Outcome o = run(f, 75);
  expect_sound(o, f);
  EXPECT_EQ(o.driving, 0u) << o.controller_stats;
  EXPECT_GT(o.stops, 100u) << o.controller_stats;
  EXPECT_EQ(json_int(o.controller_stats, "failsafe_ticks"), json_int(o.controller_stats, "ticks"))
      << o.controller_stats;
  EXPECT_NE(o.last_failsafe_reason.find("stale"), std::string::npos) << o.last_failsafe_reason;
}

}  // namespace
}  // namespace bcnav
