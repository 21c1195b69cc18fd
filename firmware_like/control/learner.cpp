#include "firmware_like/control/learner.hpp"

#include <chrono>
#include <stdexcept>

#include "firmware_like/control/prediction_error.hpp"
#include "hal/common/monotonic.hpp"

namespace bcnav::fw::control {

namespace {
float mean(std::span<const float> v) {
  double s = 0.0;
  for (const float x : v) s += x;
  return v.empty() ? 0.0f : static_cast<float>(s / static_cast<double>(v.size()));
}
// The MSE of the model's prediction for one sample (the loss before training on it).
float sample_loss(nn::Model& model, std::span<const std::uint8_t> rgb,
                  std::span<const float> target, std::span<float> scratch) {
  model.forward(rgb, scratch);
  return static_cast<float>(mean_squared_error(scratch.first(target.size()), target));
}

void check_replay(const ReplayTrainer* replay, const nn::Model& model) {
  if (replay != nullptr && (replay->buffer().frame_bytes() != model.input_size() ||
                            replay->buffer().cells() != model.outputs())) {
    throw std::invalid_argument("learner: the replay buffer's frames do not fit the network");
  }
}

}  // namespace

InlineLearner::InlineLearner(std::unique_ptr<nn::Model> model, bool int8,
                             std::unique_ptr<ReplayTrainer> replay)
    : model_(std::move(model)), int8_(int8), replay_(std::move(replay)) {
  check_replay(replay_.get(), *model_);
}

void InlineLearner::submit(std::span<const std::uint8_t> rgb, std::span<const float> target,
                           std::int64_t stamp_ns) {
  float loss = 0.0f;
  if (replay_) {
    loss = sample_loss(*model_, rgb, target, scratch_);
    replay_->add(rgb, target);
    for (int k = 0; k < replay_->options().updates; ++k) {
      replay_->update(*model_);
      ++stats_.updates;
    }
  } else {
    loss = model_->train(rgb, target);
    ++stats_.updates;
  }
  if (int8_) model_->refresh_int8();  // the int8 copy follows the float master weights
  ++stats_.samples;
  stats_.last_loss = loss;
  result_ = TrainResult{stamp_ns, loss, mean(target), stats_.samples};
  result_pending_ = true;
}

bool InlineLearner::take_result(TrainResult& out) {
  if (!result_pending_) return false;
  out = result_;
  result_pending_ = false;
  return true;
}

ThreadedLearner::ThreadedLearner(std::unique_ptr<nn::Model> master,
                                 std::array<std::unique_ptr<nn::Model>, 3> spares, bool int8,
                                 std::function<void()> on_start,
                                 std::unique_ptr<ReplayTrainer> replay)
    : master_(std::move(master)),
      spares_(std::move(spares)),
      int8_(int8),
      on_start_(std::move(on_start)),
      replay_(std::move(replay)),
      samples_(std::make_unique<hal::Latest<TrainingSample>>()) {
  check_replay(replay_.get(), *master_);
  for (std::size_t i = 0; i < spares_.size(); ++i) {
    if (!spares_[i] || !spares_[i]->same_shape(*master_) ||
        !spares_[i]->copy_weights_from(*master_)) {
      throw std::invalid_argument("ThreadedLearner: the spare networks must match the master");
    }
    weights_.slots()[i] = spares_[i].get();
  }
  thread_ = std::thread([this] { run(); });
}

ThreadedLearner::~ThreadedLearner() {
  stop();
}

void ThreadedLearner::stop() {
  stopping_.store(true);
  sample_ready_.notify();
  if (thread_.joinable()) thread_.join();
}

void ThreadedLearner::poll() {
  if (weights_.acquire()) swaps_.fetch_add(1, std::memory_order_relaxed);
}

void ThreadedLearner::submit(std::span<const std::uint8_t> rgb, std::span<const float> target,
                             std::int64_t stamp_ns) {
  TrainingSample& s = samples_->back();
  s.stamp_ns = stamp_ns;
  s.handover_ns = hal::monotonic_ns();
  std::copy(rgb.begin(), rgb.end(), s.rgb.begin());
  std::copy(target.begin(), target.end(), s.target.begin());
  if (samples_->publish()) dropped_.fetch_add(1, std::memory_order_relaxed);
  sample_ready_.notify();
}

LearnerStats ThreadedLearner::stats() const {
  LearnerStats s;
  s.samples = trained_.load(std::memory_order_relaxed);
  s.dropped = dropped_.load(std::memory_order_relaxed);
  s.last_loss = last_loss_.load(std::memory_order_relaxed);
  s.weight_swaps = swaps_.load(std::memory_order_relaxed);
  s.updates = updates_.load(std::memory_order_relaxed);
  const std::uint64_t n = staleness_count_.load(std::memory_order_relaxed);
  s.staleness_mean_ms = n ? staleness_sum_ms_.load(std::memory_order_relaxed) / double(n) : 0.0;
  s.staleness_max_ms = staleness_max_ms_.load(std::memory_order_relaxed);
  return s;
}

void ThreadedLearner::publish(std::int64_t newest_handover_ns) {
  nn::Model& next = *weights_.back();
  next.copy_weights_from(*master_);
  if (int8_) next.refresh_int8();
  weights_.publish();
  const double age_ms = static_cast<double>(hal::monotonic_ns() - newest_handover_ns) * 1e-6;
  staleness_sum_ms_.store(staleness_sum_ms_.load(std::memory_order_relaxed) + age_ms,
                          std::memory_order_relaxed);
  if (age_ms > staleness_max_ms_.load(std::memory_order_relaxed)) {
    staleness_max_ms_.store(age_ms, std::memory_order_relaxed);
  }
  staleness_count_.fetch_add(1, std::memory_order_relaxed);
}

void ThreadedLearner::run() {
  if (on_start_) on_start_();
  const std::size_t in = master_->input_size();
  const auto out = static_cast<std::size_t>(master_->outputs());
  std::uint64_t seen = 0;
  std::int64_t newest_handover_ns = 0;
  while (!stopping_.load()) {
    // With replay and a filled buffer there is always work: only look for a new sample.
    const bool busy = replay_ && replay_->buffer().size() > 0;
    seen = sample_ready_.wait(seen, std::chrono::milliseconds(busy ? 0 : 200));
    if (!samples_->acquire()) {
      if (busy) {
        replay_->update(*master_);
        updates_.fetch_add(1, std::memory_order_relaxed);
        publish(newest_handover_ns);
      }
      continue;
    }
    const TrainingSample& s = samples_->front();
    newest_handover_ns = s.handover_ns;
    const std::span<const float> target(s.target.data(), out);
    const std::span<const std::uint8_t> rgb(s.rgb.data(), in);
    float loss = 0.0f;
    if (replay_) {
      loss = sample_loss(*master_, rgb, target, scratch_);
      replay_->add(rgb, target);
      replay_->update(*master_);
    } else {
      loss = master_->train(rgb, target);
    }
    updates_.fetch_add(1, std::memory_order_relaxed);
    publish(newest_handover_ns);
    last_loss_.store(loss, std::memory_order_relaxed);
    const std::uint64_t trained = trained_.fetch_add(1, std::memory_order_relaxed) + 1;
    results_.put(TrainResult{s.stamp_ns, loss, mean(target), trained});
  }
}

}  // namespace bcnav::fw::control
