// The controller core: one fixed-rate loop over a hal::Board.
//
//   read -> labels -> forward -> policy -> write -> learn -> telemetry
//
// read: the newest scan, frame, pose and contact state (lock-free hand-overs), the learner's
// newest weights, and the input monitor's verdict; a frame it accepts has its rows packed.
// labels: the laser/pose-derived cell activations for a new frame. forward: the CNN (float or
// int8) on the new frame. policy: the mode's driver - the laser, the CNN, the CNN under the
// safety layer - or a stop when the failsafe holds. write: the drive command. learn: every
// training period, the frame and its labels to the learner (inline in lockstep, a thread in
// real time). telemetry: activations for every frame, status once a second, the event log.
//
// Everything is sized in the constructor; a tick allocates nothing and throws nothing (sizes
// are checked before the network is called).
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <span>

#include "firmware_like/cells/cells.hpp"
#include "firmware_like/control/event_log.hpp"
#include "firmware_like/control/input_monitor.hpp"
#include "firmware_like/control/learner.hpp"
#include "firmware_like/control/rate_loop.hpp"
#include "firmware_like/control/stage_stats.hpp"
#include "firmware_like/nav/blind_policy.hpp"
#include "firmware_like/nav/clearance_policy.hpp"
#include "firmware_like/nav/cnn_paper_policy.hpp"
#include "firmware_like/nav/laser_policy.hpp"
#include "firmware_like/nav/safety_layer.hpp"
#include "hal/board.hpp"

namespace bcnav::fw::control {

enum class Mode : std::uint8_t {
  kTrainLaser,  // cycles 1-2: the laser drives, the CNN trains
  kTrainCnn,    // cycle 3: the CNN drives while training; the safety layer steps in
  kTest,        // the CNN drives alone; no training; the laser only scores
};
const char* to_string(Mode mode);
std::optional<Mode> parse_mode(std::string_view text);

enum class Inference : std::uint8_t { kFloat, kInt8 };
const char* to_string(Inference inference);

// The driver in the CNN modes (train-cnn, test): one of the CNN's policies, or one of the
// experiment's baselines - the laser policy (the upper bound) and a blind one that ignores
// perception (the lower bound) - so that all of them run through the same loop, scored alike.
enum class CnnPolicy : std::uint8_t { kPaper, kClearance, kLaser, kBlind };
const char* to_string(CnnPolicy policy);
std::optional<CnnPolicy> parse_cnn_policy(std::string_view text);

enum Stage : int { kRead, kLabels, kForward, kPolicy, kWrite, kLearn, kTelemetry, kStageCount };
inline constexpr std::array<const char*, kStageCount> kStageNames{
    "read", "labels", "forward", "policy", "write", "learn", "telemetry"};

struct ControllerConfig {
  Mode mode = Mode::kTrainLaser;
  cells::LabelConfig labels{};
  Inference inference = Inference::kFloat;
  CnnPolicy cnn_policy = CnnPolicy::kPaper;
  double rate_hz = 20.0;       // real time; lockstep takes the simulation's period
  double train_rate_hz = 2.0;  // training samples per second (the paper's)
  double status_rate_hz = 1.0;
  std::uint64_t seed = 1;  // the policies' random turns
  MonitorConfig monitor{};
  nav::LaserPolicyConfig laser_policy{};
  nav::CnnPaperPolicyConfig cnn_paper{};
  nav::ClearancePolicyConfig clearance{};
  nav::BlindPolicyConfig blind{};
  nav::SafetyConfig safety{};
};

// What a run did, for the exit summary and the --stats file.
struct ControllerSummary {
  std::uint64_t ticks = 0;
  std::uint64_t frames = 0;            // new camera frames seen
  std::uint64_t forwards = 0;          // CNN inferences
  std::uint64_t training_samples = 0;  // handed to the learner
  std::uint64_t failsafe_ticks = 0;    // ticks the failsafe held the robot stopped
  std::uint64_t failsafe_events = 0;   // times it engaged
  std::uint32_t interventions = 0;
  std::uint32_t contacts = 0;
  double loss_sum = 0.0;  // sum of the per-frame MSE of prediction against labels
  std::uint64_t loss_count = 0;
  double train_loss_first = 0.0;  // training loss: mean over the first and last 20 samples
  double train_loss_last = 0.0;
  std::uint64_t drive_digest = 0;    // FNV-1a over every drive command written
  std::uint64_t clock_restarts = 0;  // lockstep: the simulation restarted (its time went back)
};

class Controller {
 public:
  // reference: optional, a network that is never trained (the initial weights); it scores
  // every training frame too, so the log shows what learning has gained on the same frames.
  Controller(hal::Board board, Learner& learner, EventLog& log, const ControllerConfig& config,
             nn::Model* reference = nullptr);

  // Runs the loop until `stop` is set or `duration_ns` of control time has passed (0 = no
  // limit). Returns the control time run.
  std::int64_t run(const std::atomic<bool>& stop, std::int64_t duration_ns);

  const ControllerSummary& summary() const { return summary_; }
  const StageStats& loop_stats() const { return loop_.stats(); }
  const InputMonitor& monitor() const { return monitor_; }
  std::int64_t period_ns() const { return period_ns_; }
  // Lockstep sleeps that timed out (the simulation late or gone); any thread may read it.
  std::uint64_t waits() const { return waits_.load(std::memory_order_relaxed); }
  // The status as published (for the exit summary).
  void fill_status(hal::StatusData& out) const;

 private:
  void tick();
  void read();
  // The new frame's pixels as every network takes them: input_size() bytes, rows packed (read()
  // packed them). What the forward, the learner and the reference network are given.
  std::span<const std::uint8_t> network_input();
  void labels();
  void forward();
  void policy();
  void write();
  void learn();
  void telemetry();
  void log_drive();
  void log_count(LogKind kind, std::uint32_t count);  // interventions, contacts so far

  hal::Board board_;
  Learner& learner_;
  EventLog& log_;
  ControllerConfig config_;
  int cells_;  // cell count
  std::int64_t period_ns_ = 0;
  RateLoop loop_;
  InputMonitor monitor_;
  nav::LaserPolicy laser_policy_;
  nav::CnnPaperPolicy cnn_paper_;
  nav::ClearancePolicy clearance_;
  nav::BlindPolicy blind_;
  nav::SafetyLayer safety_;
  nn::Model* reference_;
  std::array<float, hal::kMaxCells> reference_out_{};
  double pending_reference_loss_ = 0.0;  // of the newest sample handed to the learner
  std::int64_t pending_reference_stamp_ = -1;

  // This tick's inputs and results, all sized here.
  hal::ScanData scan_{};
  std::unique_ptr<hal::ImageData> image_;  // 196 KiB: on the heap, allocated once
  hal::PoseData pose_{};
  hal::ContactData contact_{};
  hal::LinkState link_ = hal::LinkState::kWaiting;
  bool fresh_scan_ = false, fresh_image_ = false, fresh_pose_ = false;
  bool image_usable_ = false;  // the new frame passed the monitor and fits the network
  bool labels_valid_ = false;
  std::array<float, hal::kMaxCells> target_{};
  std::array<float, hal::kMaxCells> predicted_{};
  bool have_prediction_ = false;
  bool int8_ready_ = false;  // int8 copy quantized from calibrated ranges
  int float_calibration_frames_ = 0;
  float frame_loss_ = 0.0f;
  nav::Twist command_{};
  bool stopped_by_failsafe_ = false;
  bool failsafe_was_active_ = false;
  std::uint8_t command_source_ = 0;
  std::int64_t now_ns_ = 0;
  std::int64_t last_train_ns_ = 0;
  bool trained_once_ = false;
  std::int64_t next_status_ns_ = 0;
  std::uint32_t contacts_logged_ = 0;
  std::uint32_t interventions_logged_ = 0;
  std::array<float, 20> first_losses_{};
  std::array<float, 20> last_losses_{};
  std::uint64_t train_loss_count_ = 0;
  ControllerSummary summary_;
  std::atomic<std::uint64_t> waits_{0};
  bool has_run_ = false;
};

}  // namespace bcnav::fw::control
