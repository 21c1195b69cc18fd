#include "tools/experiment/monitor.hpp"

#include <mutex>

#include "bcnav_msgs/ControllerStatusPubSubTypes.h"
#include "bcnav_msgs/DriveCommandPubSubTypes.h"
#include "bcnav_msgs/SimTickPubSubTypes.h"
#include "idl/wire/participant.hpp"

namespace bcnav::tools::experiment {

struct Monitor::Impl {
  mutable std::mutex mutex;
  MonitorSnapshot s;
  wire::Participant participant;
  // Declared after the state they write: destroyed first, so no callback outlives it.
  std::unique_ptr<wire::Reader<msg::SimTickPubSubType>> clock;
  std::unique_ptr<wire::Reader<msg::DriveCommandPubSubType>> drive;
  std::unique_ptr<wire::Reader<msg::ControllerStatusPubSubType>> status;

  Impl(int domain, const std::string& secure_dir)
      : participant({.domain = domain,
                     .name = "bcnav-experiment",
                     .secure_dir = secure_dir,
                     .identity = "inspector"}) {
    clock = std::make_unique<wire::Reader<msg::SimTickPubSubType>>(
        participant, wire::TopicId::kClock, [this](const msg::SimTick& t, const auto&) {
          std::lock_guard lock(mutex);
          if (!s.any_tick || t.tick() != s.last_tick)
            s.last_progress = std::chrono::steady_clock::now();
          s.any_tick = true;
          s.last_tick = t.tick();
          s.sim_time_ns = t.header().stamp_ns();
        });
    drive = std::make_unique<wire::Reader<msg::DriveCommandPubSubType>>(
        participant, wire::TopicId::kDrive, [this](const msg::DriveCommand& d, const auto&) {
          std::lock_guard lock(mutex);
          s.any_answer = true;
          s.last_answered = d.answers_tick();
        });
    status = std::make_unique<wire::Reader<msg::ControllerStatusPubSubType>>(
        participant, wire::TopicId::kStatus, [this](const msg::ControllerStatus& c, const auto&) {
          std::lock_guard lock(mutex);
          s.any_status = true;
          if (c.train_steps() > 0) s.train_loss = c.train_loss();
          s.train_steps = c.train_steps();
          s.interventions = c.interventions();
        });
  }
};

Monitor::Monitor(int domain, const std::string& secure_dir)
    : impl_(std::make_unique<Impl>(domain, secure_dir)) {}
Monitor::~Monitor() = default;

void Monitor::reset() {
  std::lock_guard lock(impl_->mutex);
  const float loss = impl_->s.train_loss;  // the latest loss stays on the progress line
  impl_->s = MonitorSnapshot{};
  impl_->s.train_loss = loss;
  impl_->s.last_progress = std::chrono::steady_clock::now();
}

MonitorSnapshot Monitor::snapshot() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->s;
}

}  // namespace bcnav::tools::experiment
