// The failsafe's eyes: judges every input of every tick - missing, stale or malformed - so the
// controller can stop the robot and say which input failed and why. Fixed-size state and
// fixed text buffers only; every check is allocation-free and never throws.
//
// A fault of an input stays until a fresh, valid sample of that input arrives (for the link:
// until it reports kConnected again). A malformed sample is rejected as a whole and does not
// refresh the input's age, so a sensor that only sends garbage also goes stale in the counts.
//
// Counting: a rejected sample counts once, under the first problem found in it (ray count,
// geometry, then the rays in order); a state fault (never received, stale, link lost, never
// connected) counts once per episode, when it begins.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/link.hpp"
#include "hal/types.hpp"

namespace bcnav::fw::control {

enum class Input : std::uint8_t { kScanner, kCamera, kPose, kLink };
inline constexpr std::size_t kInputCount = 4;

enum class Fault : std::uint8_t {
  kNone,
  kNeverReceived,
  kStale,
  kNanRange,
  kInfRange,
  kNegativeRange,
  kAbsurdRange,
  kBadRayCount,
  kBadGeometry,
  kWrongImageSize,
  kWrongEncoding,
  kWrongStep,
  kNonFinitePose,
  kLinkLost,
  kNeverConnected,
};
inline constexpr std::size_t kFaultCount = 15;

const char* input_name(Input input);  // "scanner", "camera", "pose", "link"
const char* fault_name(Fault fault);  // "never received", "stale", "NaN range", ...

struct MonitorConfig {
  // The control period; the stale limits are in periods of it. 40 Hz: the camera's 20 Hz is
  // every second tick.
  std::int64_t period_ns = 25'000'000;
  // An input is stale when its newest valid sample is older than this many periods. The scan
  // and the pose come every tick: 2 periods let one sample be late by up to a period (real-time
  // delivery), and a scanner that stops trips on its 3rd missed tick. The camera comes every
  // 2nd tick: 4 periods are one lost frame plus a period of lateness, and it trips 3 ticks
  // after its first missed frame was due.
  double scanner_stale_periods = 2.0;
  double camera_stale_periods = 4.0;
  double pose_stale_periods = 2.0;

  // A range is absurd above range_max_m * factor of its own scan, or above the absolute limit.
  double absurd_range_factor = 1.5;
  double absurd_range_m = 1000.0;
  std::uint32_t expected_rays = 0;  // 0: any count in 1..hal::kMaxRays

  // The network's input size; frames must be RGB8 with step_bytes >= width * 3 and fit the
  // buffer (padded rows are accepted: the controller packs them, control/packed_rows.hpp).
  std::uint16_t image_width = 256;
  std::uint16_t image_height = 256;

  // Which inputs stop the robot (a laser-only configuration does not need the camera). The
  // others are still judged and counted.
  bool require_scanner = true;
  bool require_camera = true;
  bool require_pose = true;
  bool require_link = true;
};

class InputMonitor {
 public:
  static constexpr std::size_t kReasonChars = 128;  // as hal::StatusData::failsafe_reason

  explicit InputMonitor(const MonitorConfig& config);

  // Per tick, for each input: `fresh` is what the driver's read() returned (a new sample in
  // `sample`); now_ns is the control clock, against which the sample's stamp_ns is aged.
  void check_scan(const hal::ScanData& sample, bool fresh, std::int64_t now_ns);
  void check_image(const hal::ImageData& sample, bool fresh, std::int64_t now_ns);
  void check_pose(const hal::PoseData& sample, bool fresh, std::int64_t now_ns);
  void check_link(hal::LinkState state);

  // True when no required input has a fault.
  bool ok() const;
  // Why not: the first faulty required input, in the order link (the usual root cause: when
  // it goes, the sensors go stale too), scanner, pose, camera; "(+N more)" when others are
  // faulty as well. "" when ok().
  const char* reason() const { return reason_.data(); }
  // One input's own state.
  Fault fault(Input input) const { return state(input).fault; }
  const char* reason(Input input) const { return state(input).text.data(); }
  std::size_t active_faults() const;  // required inputs with a fault

  std::uint64_t count(Input input, Fault fault) const {
    return counts_[static_cast<std::size_t>(input)][static_cast<std::size_t>(fault)];
  }
  // Every non-zero count as "input fault: n" lines into `out` (NUL-terminated, truncated when
  // it does not fit); returns the length. For the summary at exit.
  std::size_t format_counts(std::span<char> out) const;
  // Or visit them: f(Input, Fault, std::uint64_t count) for each non-zero count.
  template <class F>
  void for_each_count(F&& f) const {
    for (std::size_t i = 0; i < kInputCount; ++i) {
      for (std::size_t k = 1; k < kFaultCount; ++k) {
        if (counts_[i][k] != 0) f(static_cast<Input>(i), static_cast<Fault>(k), counts_[i][k]);
      }
    }
  }

  const MonitorConfig& config() const { return config_; }

 private:
  struct State {
    Fault fault = Fault::kNone;
    bool required = true;
    bool received = false;             // a valid sample has been seen
    std::int64_t newest_stamp_ns = 0;  // of the newest valid sample
    std::int64_t stale_limit_ns = 0;
    std::array<char, kReasonChars> text{};
  };

  State& state(Input input) { return states_[static_cast<std::size_t>(input)]; }
  const State& state(Input input) const { return states_[static_cast<std::size_t>(input)]; }
  // Sets the input's fault; counts it when `sample_fault` or when a state fault begins.
  void raise(Input input, Fault fault, bool sample_fault);
  void clear(Input input);
  // After a check without a usable fresh sample: never received, stale or still fine.
  void judge_age(Input input, std::int64_t now_ns);
  // The end of every sample check: a bad fresh sample raises its fault (its text is already
  // written); a good one refreshes the input's age; then the age is judged.
  void conclude(Input input, bool fresh, Fault bad, std::int64_t stamp_ns, std::int64_t now_ns);
  void update_reason();

  MonitorConfig config_;
  std::array<State, kInputCount> states_{};
  std::array<std::array<std::uint64_t, kFaultCount>, kInputCount> counts_{};
  std::array<char, kReasonChars> reason_{};
};

}  // namespace bcnav::fw::control
