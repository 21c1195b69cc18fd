// The online learner: trains the CNN on (image, label) samples the loop hands it and gives the
// loop the network to infer with. Without replay it trains on each sample as it comes (the
// paper: two SGD passes per sample); with a ReplayTrainer (replay_trainer.hpp) each sample goes
// into a replay buffer and training is minibatch updates drawn from it.
//
//  - InlineLearner (lockstep): one network; submit() trains it right there, inside the tick
//    (replay: K updates per new sample), and requantizes its int8 copy. Runs are
//    bit-reproducible.
//  - ThreadedLearner (real time): the master network trains on a thread of its own at lower
//    priority. After each update it copies the weights into a spare inference network (and
//    requantizes it) and publishes it through a triple buffer; the loop picks up the newest at
//    its next tick boundary (poll()), an O(1) swap. The loop never waits for the learner: a
//    sample arriving while the learner is busy replaces the one waiting (counted as dropped).
//    With replay the thread trains from the buffer continuously, at its own pace, taking each
//    new sample into the buffer between updates.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <thread>

#include "firmware_like/control/replay_trainer.hpp"
#include "firmware_like/nn/model.hpp"
#include "hal/common/latest.hpp"
#include "hal/common/mailbox_drivers.hpp"
#include "hal/types.hpp"

namespace bcnav::fw::control {

struct LearnerStats {
  std::uint64_t samples = 0;       // samples trained on
  std::uint64_t dropped = 0;       // samples replaced before the learner got to them
  float last_loss = 0.0f;          // first-pass MSE of the newest sample (before its update)
  std::uint64_t weight_swaps = 0;  // inference networks taken over by the loop
  std::uint64_t updates = 0;       // optimizer updates (replay: minibatches)
  // Threaded: how old the newest sample was when weights that had trained on it were
  // published (host time from its hand-over to the publication), mean and largest.
  double staleness_mean_ms = 0.0;
  double staleness_max_ms = 0.0;
};

// What one training sample did: the loss before its update (the MSE of the network that had
// not yet seen it) and how many samples the learner has trained on since start.
struct TrainResult {
  std::int64_t stamp_ns = 0;  // of the sample's frame
  float loss = 0.0f;
  float label_mean = 0.0f;  // mean of the sample's target
  std::uint64_t samples = 0;
};

// A training sample as the loop hands it over: the frame's pixels and its labels.
struct TrainingSample {
  std::int64_t stamp_ns = 0;
  std::int64_t handover_ns = 0;  // host monotonic time of submit()
  std::array<std::uint8_t, hal::kMaxImageBytes> rgb{};
  std::array<float, hal::kMaxCells> target{};
};

class Learner {
 public:
  virtual ~Learner() = default;
  // At the tick boundary: take newer weights if the learner has published some.
  virtual void poll() = 0;
  // The network the loop infers with until the next poll().
  virtual nn::Model& inference() = 0;
  // Hands over one sample (rgb of the network's input size, target of its output count).
  // Inline: trains now. Threaded: queues it (replacing one still waiting) and returns.
  virtual void submit(std::span<const std::uint8_t> rgb, std::span<const float> target,
                      std::int64_t stamp_ns) = 0;
  // The newest finished sample not yet taken (inline: right after submit()).
  virtual bool take_result(TrainResult& out) = 0;
  virtual LearnerStats stats() const = 0;
  // The master weights (to save at exit; the learner must be idle: call stop() first).
  virtual nn::Model& master() = 0;
  // Threaded: finishes the sample in progress and joins the thread. Inline: nothing.
  virtual void stop() {}
  // The replay trainer, when the learner learns from replay (to save its buffer at exit; the
  // learner must be idle).
  virtual ReplayTrainer* replay() { return nullptr; }
};

class InlineLearner final : public Learner {
 public:
  InlineLearner(std::unique_ptr<nn::Model> model, bool int8,
                std::unique_ptr<ReplayTrainer> replay = nullptr);
  void poll() override {}
  nn::Model& inference() override { return *model_; }
  void submit(std::span<const std::uint8_t> rgb, std::span<const float> target,
              std::int64_t stamp_ns) override;
  bool take_result(TrainResult& out) override;
  LearnerStats stats() const override { return stats_; }
  nn::Model& master() override { return *model_; }
  ReplayTrainer* replay() override { return replay_.get(); }

 private:
  std::unique_ptr<nn::Model> model_;
  bool int8_;
  std::unique_ptr<ReplayTrainer> replay_;
  std::array<float, hal::kMaxCells> scratch_{};
  LearnerStats stats_;
  TrainResult result_;
  bool result_pending_ = false;
};

class ThreadedLearner final : public Learner {
 public:
  // `master` trains; the three `spares` (same architecture) take turns as the inference
  // network. on_start runs first on the learner's thread (e.g. to lower its priority).
  ThreadedLearner(std::unique_ptr<nn::Model> master,
                  std::array<std::unique_ptr<nn::Model>, 3> spares, bool int8,
                  std::function<void()> on_start = {},
                  std::unique_ptr<ReplayTrainer> replay = nullptr);
  ~ThreadedLearner() override;

  void poll() override;
  nn::Model& inference() override { return *weights_.front(); }
  void submit(std::span<const std::uint8_t> rgb, std::span<const float> target,
              std::int64_t stamp_ns) override;
  bool take_result(TrainResult& out) override { return results_.take(out); }
  LearnerStats stats() const override;
  nn::Model& master() override { return *master_; }
  void stop() override;
  ReplayTrainer* replay() override { return replay_.get(); }

 private:
  void run();
  void publish(std::int64_t newest_handover_ns);

  std::unique_ptr<nn::Model> master_;
  std::array<std::unique_ptr<nn::Model>, 3> spares_;
  bool int8_;
  std::function<void()> on_start_;
  std::unique_ptr<ReplayTrainer> replay_;
  std::array<float, hal::kMaxCells> scratch_{};
  std::unique_ptr<hal::Latest<TrainingSample>> samples_;  // loop -> learner (big: on the heap)
  hal::Latest<nn::Model*> weights_;                       // learner -> loop
  hal::Latest<TrainResult> results_;                      // learner -> loop
  hal::Notifier sample_ready_;
  std::atomic<bool> stopping_{false};
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<std::uint64_t> trained_{0};
  std::atomic<std::uint64_t> swaps_{0};
  std::atomic<float> last_loss_{0.0f};
  std::atomic<std::uint64_t> updates_{0};
  std::atomic<double> staleness_sum_ms_{0.0};
  std::atomic<double> staleness_max_ms_{0.0};
  std::atomic<std::uint64_t> staleness_count_{0};
  std::thread thread_;
};

}  // namespace bcnav::fw::control
