#include "firmware_like/control/controller.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <tuple>
#include <utility>

#include "firmware_like/control/fixed_text.hpp"
#include "firmware_like/control/packed_rows.hpp"
#include "firmware_like/control/prediction_error.hpp"

namespace bcnav::fw::control {

namespace {

constexpr std::int64_t kSecond = 1'000'000'000;

std::uint64_t fnv1a(std::uint64_t h, const void* data, std::size_t n) {
  const auto* p = static_cast<const std::uint8_t*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 1099511628211ULL;
  }
  return h;
}

double mean_of(const float* v, std::size_t n) {
  double s = 0.0;
  for (std::size_t i = 0; i < n; ++i) s += v[i];
  return n == 0 ? 0.0 : s / static_cast<double>(n);
}

MonitorConfig monitor_config(const ControllerConfig& config, std::int64_t period_ns) {
  MonitorConfig m = config.monitor;
  m.period_ns = period_ns;
  return m;
}

template <class PolicyConfig>
PolicyConfig seeded(PolicyConfig c, std::uint64_t seed) {
  c.seed = seed;
  return c;
}

// Where a tick's drive command came from (the event log's v3).
enum Source : std::uint8_t {
  kSourceFailsafe,
  kSourceLaser,
  kSourceCnn,
  kSourceSafety,
  kSourceBlind
};

}  // namespace

const char* to_string(Mode mode) {
  switch (mode) {
    case Mode::kTrainLaser:
      return "train-laser";
    case Mode::kTrainCnn:
      return "train-cnn";
    case Mode::kTest:
      return "test";
  }
  return "?";
}

std::optional<Mode> parse_mode(std::string_view text) {
  if (text == "train-laser") return Mode::kTrainLaser;
  if (text == "train-cnn") return Mode::kTrainCnn;
  if (text == "test") return Mode::kTest;
  return std::nullopt;
}

const char* to_string(Inference inference) {
  return inference == Inference::kFloat ? "float" : "int8";
}

const char* to_string(CnnPolicy policy) {
  switch (policy) {
    case CnnPolicy::kPaper:
      return "paper";
    case CnnPolicy::kClearance:
      return "clearance";
    case CnnPolicy::kLaser:
      return "laser";
    case CnnPolicy::kBlind:
      return "blind";
  }
  return "?";
}

std::optional<CnnPolicy> parse_cnn_policy(std::string_view text) {
  for (CnnPolicy p :
       {CnnPolicy::kPaper, CnnPolicy::kClearance, CnnPolicy::kLaser, CnnPolicy::kBlind}) {
    if (text == to_string(p)) return p;
  }
  return std::nullopt;
}

Controller::Controller(hal::Board board, Learner& learner, EventLog& log,
                       const ControllerConfig& config, nn::Model* reference)
    : board_(board),
      learner_(learner),
      log_(log),
      config_(config),
      cells_(cells::cell_count(config.labels.kind)),
      period_ns_(board.clock.lockstep() && board.clock.period_ns() > 0
                     ? board.clock.period_ns()
                     : static_cast<std::int64_t>(std::llround(1e9 / config.rate_hz))),
      loop_(board.clock, period_ns_),
      monitor_(monitor_config(config, period_ns_)),
      laser_policy_(seeded(config.laser_policy, config.seed)),
      cnn_paper_(seeded(config.cnn_paper, config.seed)),
      clearance_(seeded(config.clearance, config.seed)),
      blind_(seeded(config.blind, config.seed)),
      safety_(config.safety),
      reference_(reference),
      image_(std::make_unique<hal::ImageData>()) {
  summary_.drive_digest = 1469598103934665603ULL;
  for (const char* name : kStageNames) loop_.add_stage(name);
}

std::int64_t Controller::run(const std::atomic<bool>& stop, std::int64_t duration_ns) {
  hal::Clock& clock = board_.clock;
  // Lockstep: the first deadline is wherever the simulation stands once it has started.
  if (clock.lockstep()) {
    while (!stop.load() && clock.sleep_until(0) == hal::Wake::kTimedOut) {
      waits_.fetch_add(1, std::memory_order_relaxed);
    }
  }
  // A second run() continues where the first stopped: the next deadline, not a repeat of the
  // last tick (in lockstep the clock still stands at the tick last answered).
  const std::int64_t start =
      has_run_ ? std::max(clock.now_ns(), loop_.deadline_ns()) : clock.now_ns();
  has_run_ = true;
  next_status_ns_ = start;
  loop_.start(start);
  std::int64_t ran = 0;
  while (!stop.load()) {
    const hal::Wake wake = loop_.wait();
    if (wake == hal::Wake::kStopped) break;
    if (wake == hal::Wake::kTimedOut) {
      // Lockstep, and the simulation has not reached the deadline: say so, keep waiting.
      waits_.fetch_add(1, std::memory_order_relaxed);
      monitor_.check_link(board_.link.state());
      // Unless its time went back: a restarted simulation begins again at 0 and waits for an
      // answer to its first tick. Follow it (policies, network and statistics carry on).
      const std::int64_t now = clock.now_ns();
      if (clock.lockstep() && now + period_ns_ < loop_.deadline_ns()) {
        ++summary_.clock_restarts;
        loop_.rebase(now);
        next_status_ns_ = now;
        last_train_ns_ = now;
        trained_once_ = false;
      }
      continue;
    }
    now_ns_ = clock.now_ns();
    const std::int64_t due = loop_.deadline_ns();
    tick();
    loop_.finish();
    ran += loop_.deadline_ns() - due;  // one period, or more when cycles were skipped
    // The last tick is the one before the deadline that reaches the duration: a run of
    // duration D at period P answers exactly D / P ticks.
    if (duration_ns > 0 && ran >= duration_ns) break;
  }
  return ran;
}

void Controller::tick() {
  loop_.begin_stage(kRead);
  read();
  loop_.end_stage(kRead);

  loop_.begin_stage(kLabels);
  labels();
  loop_.end_stage(kLabels);

  loop_.begin_stage(kForward);
  forward();
  loop_.end_stage(kForward);

  loop_.begin_stage(kPolicy);
  policy();
  loop_.end_stage(kPolicy);

  loop_.begin_stage(kWrite);
  write();
  loop_.end_stage(kWrite);

  loop_.begin_stage(kLearn);
  learn();
  loop_.end_stage(kLearn);

  loop_.begin_stage(kTelemetry);
  telemetry();
  loop_.end_stage(kTelemetry);
  ++summary_.ticks;
}

void Controller::read() {
  learner_.poll();  // the weight hand-over happens here, at the tick boundary
  fresh_scan_ = board_.scanner.read(scan_);
  fresh_image_ = board_.camera.read(*image_);
  fresh_pose_ = board_.pose.read(pose_);
  board_.contact.read(contact_);
  link_ = board_.link.state();

  monitor_.check_scan(scan_, fresh_scan_, now_ns_);
  monitor_.check_image(*image_, fresh_image_, now_ns_);
  monitor_.check_pose(pose_, fresh_pose_, now_ns_);
  monitor_.check_link(link_);
  if (fresh_image_) ++summary_.frames;
  image_usable_ = fresh_image_ && monitor_.fault(Input::kCamera) == Fault::kNone;
  if (image_usable_) pack_rows(*image_);  // every reader below takes the rows packed
}

std::span<const std::uint8_t> Controller::network_input() {
  return {image_->data.data(), learner_.inference().input_size()};
}

void Controller::labels() {
  labels_valid_ = false;
  if (!image_usable_ || monitor_.fault(Input::kScanner) != Fault::kNone ||
      monitor_.fault(Input::kPose) != Fault::kNone) {
    return;
  }
  labels_valid_ = cells::compute_labels(
      config_.labels, cells::view_of(scan_), pose_.x_m, pose_.y_m, pose_.yaw_rad,
      std::span(target_.data(), static_cast<std::size_t>(cells_)));
}

void Controller::forward() {
  if (!image_usable_) return;
  nn::Model& net = learner_.inference();
  const auto pixels = network_input();
  const auto out = std::span(predicted_.data(), static_cast<std::size_t>(cells_));
  if (config_.inference == Inference::kInt8 && !int8_ready_ &&
      (learner_.stats().samples > 0 || float_calibration_frames_ > 0)) {
    // The int8 copy needs activation ranges: training records them, and so does every float
    // forward. Until a window of frames has been seen, infer in float and requantize.
    net.refresh_int8();
    int8_ready_ = learner_.stats().samples > 0 || float_calibration_frames_ >= 16;
  }
  if (config_.inference == Inference::kInt8 && int8_ready_) {
    net.forward_int8(pixels, out);
  } else {
    net.forward(pixels, out);
    ++float_calibration_frames_;
  }
  have_prediction_ = true;
  ++summary_.forwards;
  if (labels_valid_) {
    const auto n = static_cast<std::size_t>(cells_);
    frame_loss_ = static_cast<float>(
        mean_squared_error(std::span(predicted_.data(), n), std::span(target_.data(), n)));
    summary_.loss_sum += frame_loss_;
    ++summary_.loss_count;
  }
}

void Controller::policy() {
  const double dt = static_cast<double>(period_ns_) * 1e-9;
  const bool failsafe = !monitor_.ok();
  if (failsafe) {
    command_ = nav::Twist{};
    command_source_ = kSourceFailsafe;
    ++summary_.failsafe_ticks;
    if (!failsafe_was_active_) ++summary_.failsafe_events;
  } else {
    const cells::ScanView view = cells::view_of(scan_);
    const bool cnn_can_drive = cells::is_boundary(config_.labels.kind) && have_prediction_;
    const bool baseline =
        config_.cnn_policy == CnnPolicy::kLaser || config_.cnn_policy == CnnPolicy::kBlind;
    const auto predicted =
        std::span<const float>(predicted_.data(), static_cast<std::size_t>(cells_));
    // The mode's driver and where its command comes from.
    auto drive = [&]() -> std::pair<nav::Twist, Source> {
      switch (config_.cnn_policy) {
        case CnnPolicy::kPaper:
          return {cnn_paper_.step(predicted, dt), kSourceCnn};
        case CnnPolicy::kClearance:
          return {clearance_.step(predicted, dt), kSourceCnn};
        case CnnPolicy::kLaser:
          return {laser_policy_.step(view, dt), kSourceLaser};
        case CnnPolicy::kBlind:
          return {blind_.step(dt), kSourceBlind};
      }
      return {nav::Twist{}, kSourceFailsafe};
    };
    if (config_.mode == Mode::kTrainLaser || (!cnn_can_drive && !baseline)) {
      // Grid and head-direction cells say nothing about walls: the laser drives those runs.
      command_ = laser_policy_.step(view, dt);
      command_source_ = kSourceLaser;
    } else if (config_.mode == Mode::kTrainCnn) {
      const auto [driven, source] = drive();
      if (const auto take_over = safety_.step(view, contact_, dt)) {
        command_ = *take_over;
        command_source_ = kSourceSafety;
      } else {
        command_ = driven;
        command_source_ = source;
      }
    } else {
      // test: the laser is read for scoring only (and by the laser baseline)
      std::tie(command_, command_source_) = drive();
    }
  }
  if (failsafe != failsafe_was_active_) {
    LogRecord r;
    r.kind = LogKind::kFailsafe;
    r.stamp_ns = now_ns_;
    r.tick = summary_.ticks;
    r.v[0] = failsafe ? 1.0 : 0.0;
    FixedText(r.text).str(failsafe ? monitor_.reason() : "");
    log_.append(r);
  }
  failsafe_was_active_ = failsafe;
}

void Controller::write() {
  hal::DriveCommand c;
  c.stamp_ns = now_ns_;
  c.linear_mps = command_.linear_mps;
  c.angular_rps = command_.angular_rps;
  c.stop = command_source_ == kSourceFailsafe;
  board_.drive.write(c);
  summary_.drive_digest = fnv1a(summary_.drive_digest, &c.linear_mps, sizeof c.linear_mps);
  summary_.drive_digest = fnv1a(summary_.drive_digest, &c.angular_rps, sizeof c.angular_rps);
  summary_.drive_digest = fnv1a(summary_.drive_digest, &c.stop, sizeof c.stop);
  log_drive();
}

void Controller::log_drive() {
  LogRecord r;
  r.kind = LogKind::kDrive;
  r.stamp_ns = now_ns_;
  r.tick = summary_.ticks;
  r.v = {command_.linear_mps, command_.angular_rps, command_source_ == kSourceFailsafe ? 1.0 : 0.0,
         static_cast<double>(command_source_)};
  log_.append(r);
}

void Controller::learn() {
  if (config_.mode != Mode::kTest && labels_valid_) {
    const std::int64_t train_period =
        static_cast<std::int64_t>(std::llround(1e9 / config_.train_rate_hz));
    if (!trained_once_ || now_ns_ - last_train_ns_ >= train_period) {
      trained_once_ = true;
      last_train_ns_ = now_ns_;
      const auto pixels = network_input();
      const auto target = std::span<const float>(target_.data(), static_cast<std::size_t>(cells_));
      learner_.submit(pixels, target, now_ns_);
      ++summary_.training_samples;
      if (reference_ != nullptr) {
        // The same frame through the untrained network: what the learning has gained.
        reference_->forward(pixels, std::span(reference_out_.data(), target.size()));
        pending_reference_loss_ =
            mean_squared_error(std::span(reference_out_.data(), target.size()), target);
        pending_reference_stamp_ = now_ns_;
      }
    }
  }
  // Results come back in the same tick (inline) or a few ticks later (the learner's thread).
  TrainResult result;
  bool took_any = false;
  while (learner_.take_result(result)) {
    took_any = true;
    if (train_loss_count_ < first_losses_.size()) first_losses_[train_loss_count_] = result.loss;
    last_losses_[train_loss_count_ % last_losses_.size()] = result.loss;
    ++train_loss_count_;
    LogRecord r;
    r.kind = LogKind::kTrain;
    r.stamp_ns = result.stamp_ns;
    r.tick = summary_.ticks;
    r.v = {result.loss, static_cast<double>(result.samples), result.label_mean,
           pending_reference_stamp_ == result.stamp_ns ? pending_reference_loss_ : std::nan("")};
    log_.append(r);
  }
  if (took_any) {  // the summary's loss windows change only with a new result
    const std::size_t n = std::min<std::size_t>(train_loss_count_, first_losses_.size());
    summary_.train_loss_first = mean_of(first_losses_.data(), n);
    summary_.train_loss_last = mean_of(last_losses_.data(), n);
  }
}

void Controller::telemetry() {
  if (fresh_image_ && have_prediction_ && image_usable_) {
    hal::ActivationsData a;
    a.stamp_ns = image_->stamp_ns;
    a.cells = static_cast<std::uint8_t>(config_.labels.kind);
    a.count = static_cast<std::uint8_t>(cells_);
    std::copy_n(predicted_.begin(), cells_, a.predicted.begin());
    if (labels_valid_) std::copy_n(target_.begin(), cells_, a.target.begin());
    a.loss = labels_valid_ ? frame_loss_ : std::nanf("");
    board_.telemetry.publish(a);
  }
  if (safety_.interventions() != interventions_logged_) {
    interventions_logged_ = safety_.interventions();
    log_count(LogKind::kIntervention, interventions_logged_);
  }
  if (contact_.contacts_total != contacts_logged_) {
    contacts_logged_ = contact_.contacts_total;
    log_count(LogKind::kContact, contacts_logged_);
  }
  summary_.interventions = safety_.interventions();
  summary_.contacts = contact_.contacts_total;
  if (now_ns_ >= next_status_ns_) {
    next_status_ns_ += static_cast<std::int64_t>(std::llround(1e9 / config_.status_rate_hz));
    if (next_status_ns_ <= now_ns_) next_status_ns_ = now_ns_ + kSecond;
    hal::StatusData s;
    fill_status(s);
    board_.telemetry.publish(s);
  }
}

void Controller::log_count(LogKind kind, std::uint32_t count) {
  LogRecord r;
  r.kind = kind;
  r.stamp_ns = now_ns_;
  r.tick = summary_.ticks;
  r.v[0] = count;
  log_.append(r);
}

void Controller::fill_status(hal::StatusData& s) const {
  s.stamp_ns = now_ns_;
  FixedText(s.mode).str(to_string(config_.mode));
  s.failsafe_active = !monitor_.ok();
  FixedText(s.failsafe_reason).str(monitor_.ok() ? "" : monitor_.reason());
  control::fill_status(loop_.stats(), s);
  const LearnerStats ls = learner_.stats();
  s.train_loss = ls.last_loss;
  s.train_steps = ls.samples;
  s.interventions = safety_.interventions();
  s.contacts = contact_.contacts_total;
}

}  // namespace bcnav::fw::control
