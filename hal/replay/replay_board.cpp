#include "hal/replay/replay_board.hpp"

#include <pthread.h>

#include <array>
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "hal/common/clocks.hpp"
#include "hal/common/latest.hpp"
#include "hal/common/mailbox_drivers.hpp"
#include "hal/dds/convert.hpp"
#include "hal/replay/tick_assembler.hpp"

namespace bcnav::hal::replay {

namespace {

// The controller hears its robot as long as the recording lasts.
class ReplayLink final : public Link {
 public:
  LinkState state() override { return LinkState::kConnected; }
};

// Telemetry is not compared (only the drive commands are); counted, to show it was produced.
class CountingTelemetry final : public Telemetry {
 public:
  void publish(const ActivationsData&) override {
    activations.fetch_add(1, std::memory_order_relaxed);
  }
  void publish(const StatusData&) override { status.fetch_add(1, std::memory_order_relaxed); }
  std::atomic<std::uint64_t> activations{0};
  std::atomic<std::uint64_t> status{0};
};

struct Answer {
  std::uint64_t tick = 0;
  DriveValues values;
};

// The control thread's commands to the reader thread: a fixed ring under a mutex (a short,
// uncontended lock and one futex wake; no allocation on the control thread).
class AnswerBox {
 public:
  void put(const Answer& a) {
    {
      std::lock_guard lock(mutex_);
      if (count_ == ring_.size()) {
        ++overflows_;
      } else {
        ring_[(head_ + count_) % ring_.size()] = a;
        ++count_;
      }
    }
    cv_.notify_one();
  }
  // Waits until an answer is there or `stop` is set; moves every answer to `sink`.
  template <class Sink>
  void drain_wait(const std::atomic<bool>& stop, Sink&& sink, bool wait) {
    std::unique_lock lock(mutex_);
    if (wait) {
      cv_.wait(lock, [&] { return count_ > 0 || stop.load(std::memory_order_acquire); });
    }
    while (count_ > 0) {
      const Answer a = ring_[head_];
      head_ = (head_ + 1) % ring_.size();
      --count_;
      sink(a);
    }
  }
  void wake() {
    { std::lock_guard lock(mutex_); }
    cv_.notify_all();
  }
  std::uint64_t overflows() {
    std::lock_guard lock(mutex_);
    return overflows_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::array<Answer, 64> ring_{};
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  std::uint64_t overflows_ = 0;
};

class ReplayDrive final : public Drive {
 public:
  ReplayDrive(LockstepClock& clock, AnswerBox& box) : clock_(clock), box_(box) {}
  void write(const DriveCommand& c) override {
    // Lockstep: a command answers the tick the clock stands at, as the DDS board's does.
    box_.put(Answer{clock_.tick(),
                    DriveValues{c.linear_mps, c.angular_rps,
                                static_cast<std::uint8_t>(c.stop ? msg::DRIVE_FLAG_STOP : 0)}});
  }

 private:
  LockstepClock& clock_;
  AnswerBox& box_;
};

}  // namespace

struct ReplayBoard::Impl final : TickSink {
  Impl(std::unique_ptr<MessageSource> s, const ReplayBoardOptions& o)
      : source(std::move(s)), clock(o.patience), assembler(source->name(), *this) {}

  bool on_tick(const AssembledTick& t) override {
    if (stopping.load(std::memory_order_acquire)) return false;
    if (t.scan != nullptr) {
      dds::to_hal(*t.scan, scan.back());
      scan.publish();
    }
    if (t.pose != nullptr) {
      dds::to_hal(*t.pose, pose.back());
      pose.publish();
    }
    if (t.camera != nullptr) {
      dds::to_hal(*t.camera, camera.back());
      camera.publish();
    }
    if (!t.contacts.empty()) {
      for (const msg::Contact& c : t.contacts) contacts.add(c);
      contact.put(contacts.data());
    }
    const std::uint64_t tick = t.tick->tick();
    {
      std::lock_guard lock(compare_mutex);
      comparator.tick_replayed(tick);
    }
    clock.reached(t.tick->header().stamp_ns(), tick, t.tick->period_ns());
    // The simulation's side of lockstep: the next tick only once this one is answered.
    bool answered = false;
    while (!answered && !stopping.load(std::memory_order_acquire)) {
      answers.drain_wait(
          stopping,
          [&](const Answer& a) {
            std::lock_guard lock(compare_mutex);
            comparator.replayed(a.tick, a.values);
            if (a.tick >= tick) answered = true;
          },
          true);
    }
    return answered;
  }

  void on_recorded_drive(const msg::DriveCommand& c) override {
    std::lock_guard lock(compare_mutex);
    comparator.recorded(c.answers_tick(), DriveValues{c.linear_mps(), c.angular_rps(), c.flags()});
  }

  void run() {
    pthread_setname_np(pthread_self(), "bcnav-replay");
    try {
      source->read([this](const RecordedMessage& m) { return assembler.add(m); });
      if (!stopping.load(std::memory_order_acquire)) {
        assembler.finish();
        // Answers to the last tick written after it was released, before the clock stops.
        answers.drain_wait(
            stopping,
            [&](const Answer& a) {
              std::lock_guard lock(compare_mutex);
              comparator.replayed(a.tick, a.values);
            },
            false);
        finished = !stopping.load(std::memory_order_acquire);
      }
    } catch (const std::exception& e) {
      std::lock_guard lock(compare_mutex);
      error = e.what();
    }
    clock.request_stop();
  }

  std::unique_ptr<MessageSource> source;
  LockstepClock clock;

  // Sensor hand-overs: the reader thread produces, the control thread consumes.
  Latest<ScanData> scan;
  Latest<ImageData> camera;
  Latest<PoseData> pose;
  Latest<ContactData> contact;
  dds::ContactTracker contacts;  // reader thread only

  AnswerBox answers;
  LatestScanner scanner{scan};
  LatestCamera camera_driver{camera};
  LatestPose pose_driver{pose};
  LatestContact contact_driver{contact};
  ReplayDrive drive{clock, answers};
  CountingTelemetry telemetry;
  ReplayLink link;

  std::mutex compare_mutex;
  DriveComparator comparator;        // under compare_mutex
  std::optional<std::string> error;  // under compare_mutex
  TickAssembler assembler;           // reader thread only
  std::atomic<bool> stopping{false};
  bool finished = false;  // written by the reader thread before it ends
  std::once_flag stop_once;
  std::thread reader;
  std::optional<ReplayBoardResult> result;  // once computed (the comparator finishes once)
};

ReplayBoard::ReplayBoard(std::unique_ptr<MessageSource> source, const ReplayBoardOptions& options)
    : impl_(std::make_unique<Impl>(std::move(source), options)) {
  impl_->reader = std::thread([impl = impl_.get()] { impl->run(); });
}

ReplayBoard::~ReplayBoard() {
  stop();
}

hal::Board ReplayBoard::board() {
  Impl& b = *impl_;
  return hal::Board{b.clock,          b.scanner, b.camera_driver, b.pose_driver,
                    b.contact_driver, b.drive,   b.telemetry,     b.link};
}

void ReplayBoard::stop() {
  Impl& b = *impl_;
  std::call_once(b.stop_once, [&b] {
    b.stopping.store(true, std::memory_order_release);
    b.answers.wake();
    b.clock.request_stop();
    if (b.reader.joinable()) b.reader.join();
  });
}

ReplayBoardResult ReplayBoard::result() {
  Impl& b = *impl_;
  stop();  // joins the reader: it ended on its own at the end of the recording, or stops now
  if (b.result) return *b.result;
  ReplayBoardResult r;
  {
    std::lock_guard lock(b.compare_mutex);
    r.report = b.comparator.finish();
    r.error = b.error;
  }
  r.finished = b.finished;
  r.damage = b.source->damage();
  const AssemblerCounters& c = b.assembler.counters();
  r.messages = c.messages;
  r.repeated_ticks = c.repeated;
  r.incomplete_ticks = c.incomplete;
  r.backwards_ticks = c.backwards;
  r.recorded_commands = c.drive_commands;
  r.answer_overflows = b.answers.overflows();
  b.result = r;
  return r;
}

const std::string& ReplayBoard::source_name() const {
  return impl_->source->name();
}

}  // namespace bcnav::hal::replay
