#include "control/learner.hpp"

#include <chrono>
#include <stdexcept>

namespace bcnav::fw::control {

namespace {
float mean(std::span<const float> v) {
  double s = 0.0;
  for (const float x : v) s += x;
  return v.empty() ? 0.0f : static_cast<float>(s / static_cast<double>(v.size()));
}
}  // namespace

InlineLearner::InlineLearner(std::unique_ptr<nn::Model> model, bool int8)
    : model_(std::move(model)), int8_(int8) {}

void InlineLearner::submit(std::span<const std::uint8_t> rgb, std::span<const float> target,
                           std::int64_t stamp_ns) {
  const float loss = model_->train(rgb, target);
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
                                 std::function<void()> on_start)
    : master_(std::move(master)),
      spares_(std::move(spares)),
      int8_(int8),
      on_start_(std::move(on_start)),
      samples_(std::make_unique<hal::Latest<TrainingSample>>()) {
  for (std::size_t i = 0; i < spares_.size(); ++i) {
    if (!spares_[i] || !(spares_[i]->arch() == master_->arch()) ||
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
  return s;
}

void ThreadedLearner::run() {
  if (on_start_) on_start_();
  const std::size_t in = master_->arch().input_size();
  const auto out = static_cast<std::size_t>(master_->arch().out);
  std::uint64_t seen = 0;
  while (!stopping_.load()) {
    seen = sample_ready_.wait(seen, std::chrono::milliseconds(200));
    if (!samples_->acquire()) continue;
    const TrainingSample& s = samples_->front();
    const std::span<const float> target(s.target.data(), out);
    const float loss = master_->train(std::span(s.rgb.data(), in), target);
    nn::Model& next = *weights_.back();
    next.copy_weights_from(*master_);
    if (int8_) next.refresh_int8();
    weights_.publish();
    last_loss_.store(loss, std::memory_order_relaxed);
    const std::uint64_t trained = trained_.fetch_add(1, std::memory_order_relaxed) + 1;
    results_.put(TrainResult{s.stamp_ns, loss, mean(target), trained});
  }
}

}  // namespace bcnav::fw::control
