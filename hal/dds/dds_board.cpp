#include "hal/dds/dds_board.hpp"

#include <pthread.h>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <optional>
#include <random>
#include <thread>

#include "hal/common/clocks.hpp"
#include "hal/common/latest.hpp"
#include "hal/common/mailbox_drivers.hpp"
#include "hal/dds/answer_repeat.hpp"
#include "hal/dds/convert.hpp"
#include "hal/dds/tick_gate.hpp"
#include "idl/wire/endpoints.hpp"

namespace bcnav::hal::dds {

namespace {

constexpr std::size_t kMaxThreadIds = 8;

// The receive side of one topic. Fast DDS 2.x calls a reader's listener from whichever thread
// received the data (a UDP or shared-memory receive thread, the data-sharing listener, or the
// writer's own thread for intra-process delivery) and serialises the calls with the reader's
// own mutex, but that is not a documented guarantee; Latest<> has exactly one producer, so the
// producer side is guarded here too (uncontended: a few tens of ns), and the census below
// shows what actually happens (DdsBoardStats::listener_threads / listener_overlaps).
struct TopicState {
  std::mutex mutex;
  std::atomic<int> inside{0};
  std::atomic<std::uint64_t> overlaps{0};
  std::atomic<std::uint64_t> received{0};
  std::atomic<std::uint64_t> gaps{0};
  std::atomic<std::uint64_t> resets{0};
  std::atomic<std::uint32_t> threads{0};
  std::array<std::thread::id, kMaxThreadIds> ids{};  // under mutex
  std::optional<std::uint64_t> last_seq;             // under mutex
};

// One listener call: overlap check, then the producer lock, the thread census and the seq.
class ListenerScope {
 public:
  ListenerScope(TopicState& t, std::uint64_t seq) : t_(t) {
    if (t_.inside.fetch_add(1, std::memory_order_acq_rel) != 0) {
      t_.overlaps.fetch_add(1, std::memory_order_relaxed);
    }
    lock_ = std::unique_lock(t_.mutex);
    const std::uint32_t n = t_.threads.load(std::memory_order_relaxed);
    const auto id = std::this_thread::get_id();
    const auto end = t_.ids.begin() + n;
    if (std::find(t_.ids.begin(), end, id) == end && n < kMaxThreadIds) {
      t_.ids[n] = id;
      t_.threads.store(n + 1, std::memory_order_relaxed);
    }
    if (t_.last_seq) {
      if (seq > *t_.last_seq + 1) {
        t_.gaps.fetch_add(seq - *t_.last_seq - 1, std::memory_order_relaxed);
      } else if (seq <= *t_.last_seq) {
        t_.resets.fetch_add(1, std::memory_order_relaxed);
      }
    }
    t_.last_seq = seq;
    t_.received.fetch_add(1, std::memory_order_relaxed);
  }
  ~ListenerScope() {
    lock_.unlock();
    t_.inside.fetch_sub(1, std::memory_order_acq_rel);
  }
  ListenerScope(const ListenerScope&) = delete;
  ListenerScope& operator=(const ListenerScope&) = delete;

 private:
  TopicState& t_;
  std::unique_lock<std::mutex> lock_;
};

std::uint32_t random_session() {
  std::random_device rd;
  std::uint32_t s = 0;
  while (s == 0) s = rd();
  return s;
}

// Connected while both the simulation's scan and clock writers are matched; Lost once they
// were and are not any more (a graceful shutdown unmatches at once, a crash after the
// participant lease, 20 s by default). So that a killed simulation is not "connected" for those
// 20 s, a real-time board also calls the link lost while the clock, which bcnav-sim publishes
// every period, has been silent for longer than `silence_ns` (0: off; lockstep, where a
// simulation waiting for its peers is silent for good reasons); its next tick connects again.
class MatchLink final : public Link {
 public:
  void watch(const wire::MatchCounter* scan, const wire::MatchCounter* clock,
             const std::atomic<std::int64_t>* last_tick_ns, std::int64_t silence_ns) {
    scan_ = scan;
    clock_ = clock;
    last_tick_ns_ = last_tick_ns;
    silence_ns_ = silence_ns;
  }
  LinkState state() override {
    if (scan_ == nullptr || clock_ == nullptr) return LinkState::kWaiting;
    if (scan_->current() > 0 && clock_->current() > 0) {
      if (silence_ns_ > 0 && last_tick_ns_ != nullptr) {
        const std::int64_t heard = last_tick_ns_->load(std::memory_order_relaxed);
        if (heard > 0 && monotonic_ns() - heard > silence_ns_) return LinkState::kLost;
      }
      return LinkState::kConnected;
    }
    if (scan_->total() > 0 && clock_->total() > 0) return LinkState::kLost;
    return LinkState::kWaiting;
  }

 private:
  const wire::MatchCounter* scan_ = nullptr;
  const wire::MatchCounter* clock_ = nullptr;
  const std::atomic<std::int64_t>* last_tick_ns_ = nullptr;  // monotonic, 0: none yet
  std::int64_t silence_ns_ = 0;
};

}  // namespace

struct DdsBoard::Impl {
  explicit Impl(const DdsBoardOptions& o)
      : options(o),
        session(o.session != 0 ? o.session : random_session()),
        lockstep_clock(o.lockstep_patience) {}

  TopicState& topic(SensorTopic t) { return topics[index(t)]; }

  // After a sample is readable: tell the gate; the release happens under the gate's mutex so
  // two topics completing ticks on two threads cannot reach them out of order.
  void gate_sample(GateStream stream, std::int64_t stamp_ns) {
    if (!options.lockstep) return;
    std::lock_guard lock(gate_mutex);
    if (auto r = gate.on_sample(stream, stamp_ns)) {
      lockstep_clock.reached(r->stamp_ns, r->tick, r->period_ns);
    }
  }

  void on_scan(const msg::LaserScan& s) {
    {
      ListenerScope scope(topic(SensorTopic::kScan), s.header().seq());
      to_hal(s, scan.back());
      scan.publish();
    }
    gate_sample(kGateScan, s.header().stamp_ns());
  }
  void on_pose(const msg::Pose2D& p) {
    {
      ListenerScope scope(topic(SensorTopic::kPose), p.header().seq());
      to_hal(p, pose.back());
      pose.publish();
    }
    gate_sample(kGatePose, p.header().stamp_ns());
  }
  void on_camera(const msg::CameraFrame& f) {
    {
      // f is a loan of the writer's shared memory: this is the one copy of the frame.
      ListenerScope scope(topic(SensorTopic::kCamera), f.header().seq());
      to_hal(f, camera.back());
      camera.publish();
    }
    gate_sample(kGateCamera, f.header().stamp_ns());
  }
  void on_contact(const msg::Contact& c) {
    {
      ListenerScope scope(topic(SensorTopic::kContact), c.header().seq());
      contacts.add(c);
      contact.put(contacts.data());
    }
    gate_sample(kGateContact, c.header().stamp_ns());
  }
  void on_tick(const msg::SimTick& t) {
    ListenerScope scope(topic(SensorTopic::kClock), t.header().seq());
    sim_session.store(t.session(), std::memory_order_relaxed);
    last_tick_ns.store(monotonic_ns(), std::memory_order_relaxed);  // the link's liveness
    // A real-time simulation's ticks are for information; so are all ticks to a real-time board.
    if (!options.lockstep || t.clock_mode() != msg::CLOCK_MODE_LOCKSTEP) {
      ticks_ignored.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    const TickInfo info{t.header().stamp_ns(), t.tick(), t.period_ns(), t.session(), t.published()};
    std::lock_guard lock(gate_mutex);
    if (auto r = gate.on_tick(info)) {
      lockstep_clock.reached(r->stamp_ns, r->tick, r->period_ns);
    }
    // The controller answers each tick once; when the simulation shows it never got the
    // answer, the sender writes it again.
    if (answer_repeat.on_sim_tick(t.session(), t.tick())) wake.notify();
  }

  void send_loop();
  void send_pending();

  const DdsBoardOptions options;
  const std::uint32_t session;

  // Sensor hand-overs: listener threads produce, the control thread consumes.
  Latest<ScanData> scan;
  Latest<ImageData> camera;
  Latest<PoseData> pose;
  Latest<ContactData> contact;
  ContactTracker contacts;  // under the contact topic's mutex
  std::array<TopicState, kSensorTopics> topics;

  // Output hand-overs: the control thread produces, the sender thread consumes.
  Latest<DriveCommand> drive_out;
  Latest<ActivationsData> activations_out;
  Latest<StatusData> status_out;
  Notifier wake;

  RealtimeClock realtime_clock;
  LockstepClock lockstep_clock;
  mutable std::mutex gate_mutex;  // the lockstep rules' state: gate and answer_repeat
  TickGate gate;
  AnswerRepeat answer_repeat;  // SimTicks from the clock listener, answers from the sender
  std::atomic<std::uint64_t> ticks_ignored{0};
  std::atomic<std::uint32_t> sim_session{0};
  std::atomic<std::int64_t> last_tick_ns{0};  // when a SimTick last arrived (monotonic)

  LatestScanner scanner{scan};
  LatestCamera camera_driver{camera};
  LatestPose pose_driver{pose};
  LatestContact contact_driver{contact};
  LatestDrive drive_driver{drive_out, wake};
  LatestTelemetry telemetry_driver{activations_out, status_out, wake};
  MatchLink link;

  std::atomic<std::uint64_t> drive_sent{0};
  std::atomic<std::uint64_t> drive_resent{0};
  // Sender thread only: the newest command sent, and the tick it answers.
  DriveCommand last_drive;
  std::uint64_t last_answers = 0;
  std::atomic<std::uint64_t> activations_sent{0};
  std::atomic<std::uint64_t> status_sent{0};
  std::atomic<std::uint64_t> failed_writes{0};

  // Created last, destroyed first: its listeners use everything above.
  std::unique_ptr<wire::ControllerEndpoints> wire;
  std::atomic<bool> stopping{false};
  std::once_flag stop_once;
  std::thread sender;
};

void DdsBoard::Impl::send_pending() {
  auto count = [this](bool ok, std::atomic<std::uint64_t>& sent) {
    (ok ? sent : failed_writes).fetch_add(1, std::memory_order_relaxed);
  };
  // The drive command first: in lockstep the simulation waits for it.
  if (drive_out.acquire()) {
    const DriveCommand& c = drive_out.front();
    std::uint64_t answers = 0;
    if (options.lockstep) {
      const std::int64_t period = lockstep_clock.period_ns();
      if (period > 0 && c.stamp_ns >= 0) answers = static_cast<std::uint64_t>(c.stamp_ns / period);
    }
    if (options.lockstep) {
      std::lock_guard lock(gate_mutex);
      answer_repeat.on_answer_written(answers);
    }
    count(wire->drive.publish([&](msg::DriveCommand& m) { to_wire(c, answers, session, m); }),
          drive_sent);
    last_drive = c;
    last_answers = answers;
  }
  bool repeat = false;
  if (options.lockstep) {
    std::lock_guard lock(gate_mutex);
    repeat = answer_repeat.take_due();  // due only once an answer was written: last_drive's
  }
  if (repeat) {
    count(wire->drive.publish(
              [&](msg::DriveCommand& m) { to_wire(last_drive, last_answers, session, m); }),
          drive_resent);
  }
  if (activations_out.acquire()) {
    const ActivationsData& a = activations_out.front();
    count(wire->activations->publish([&](msg::Activations& m) { to_wire(a, m); }),
          activations_sent);
  }
  if (status_out.acquire()) {
    const StatusData& s = status_out.front();
    count(wire->status->publish([&](msg::ControllerStatus& m) { to_wire(s, m); }), status_sent);
  }
}

void DdsBoard::Impl::send_loop() {
  pthread_setname_np(pthread_self(), "bcnav-dds-send");
  std::uint64_t seen = 0;
  while (!stopping.load(std::memory_order_acquire)) {
    // The timeout only bounds how late a lost wake-up could be noticed; notify() is the path.
    seen = wake.wait(seen, std::chrono::milliseconds(100));
    if (stopping.load(std::memory_order_acquire)) break;
    send_pending();
  }
  // The control thread's last command may have been handed over just before the stop: send it,
  // and give the reliable drive topic a moment to deliver it before the writer goes. Without
  // this a lockstep simulation whose last tick was answered at exit waited for that answer for
  // ever (seen in bcnav-experiment: sim and controller with the same --duration).
  send_pending();
  wire->drive.raw().wait_for_acknowledgments(eprosima::fastrtps::Duration_t(1, 0));
}

DdsBoard::DdsBoard(const DdsBoardOptions& options) : impl_(std::make_unique<Impl>(options)) {
  Impl& b = *impl_;
  b.wire = std::make_unique<wire::ControllerEndpoints>(
      wire::ControllerEndpoints::Options{.participant = {.domain = options.domain,
                                                         .name = options.participant_name,
                                                         .secure_dir = options.secure_dir,
                                                         .identity = "controller"}},
      wire::ControllerEndpoints::Handlers{
          .on_scan = [&b](const msg::LaserScan& s) { b.on_scan(s); },
          .on_camera = [&b](const msg::CameraFrame& f) { b.on_camera(f); },
          .on_pose = [&b](const msg::Pose2D& p) { b.on_pose(p); },
          .on_contact = [&b](const msg::Contact& c) { b.on_contact(c); },
          .on_tick = [&b](const msg::SimTick& t) { b.on_tick(t); }});
  b.link.watch(&b.wire->scan, &b.wire->clock, &b.last_tick_ns,
               options.lockstep ? 0 : std::chrono::nanoseconds(options.clock_silence).count());
  b.sender = std::thread([&b] { b.send_loop(); });
}

DdsBoard::~DdsBoard() {
  stop();
  impl_->wire.reset();
}

hal::Board DdsBoard::board() {
  Impl& b = *impl_;
  Clock& clock = b.options.lockstep ? static_cast<Clock&>(b.lockstep_clock)
                                    : static_cast<Clock&>(b.realtime_clock);
  return hal::Board{
      clock,          b.scanner,          b.camera_driver, b.pose_driver, b.contact_driver,
      b.drive_driver, b.telemetry_driver, b.link};
}

void DdsBoard::stop() {
  Impl& b = *impl_;
  std::call_once(b.stop_once, [&b] {
    b.stopping.store(true, std::memory_order_release);
    b.lockstep_clock.request_stop();
    b.realtime_clock.request_stop();
    b.wake.notify();
    if (b.sender.joinable()) b.sender.join();
  });
}

DdsBoardStats DdsBoard::stats() const {
  const Impl& b = *impl_;
  DdsBoardStats s;
  for (std::size_t i = 0; i < kSensorTopics; ++i) {
    const TopicState& t = b.topics[i];
    s.received[i] = t.received.load(std::memory_order_relaxed);
    s.seq_gaps[i] = t.gaps.load(std::memory_order_relaxed);
    s.seq_resets[i] = t.resets.load(std::memory_order_relaxed);
    s.listener_threads[i] = t.threads.load(std::memory_order_relaxed);
    s.listener_overlaps[i] = t.overlaps.load(std::memory_order_relaxed);
  }
  {
    std::lock_guard lock(b.gate_mutex);
    const TickGateCounters& g = b.gate.counters();
    s.ticks_reached = g.reached;
    s.ticks_repeated = g.repeated;
    s.ticks_incomplete = g.incomplete;
    s.ticks_superseded = g.superseded;
    s.ticks_backwards = g.backwards;
    s.sim_restarts = g.restarts;
  }
  s.ticks_ignored = b.ticks_ignored.load(std::memory_order_relaxed);
  s.sim_session = b.sim_session.load(std::memory_order_relaxed);
  s.drive_sent = b.drive_sent.load(std::memory_order_relaxed);
  s.drive_resent = b.drive_resent.load(std::memory_order_relaxed);
  s.activations_sent = b.activations_sent.load(std::memory_order_relaxed);
  s.status_sent = b.status_sent.load(std::memory_order_relaxed);
  s.failed_writes = b.failed_writes.load(std::memory_order_relaxed);
  return s;
}

std::uint32_t DdsBoard::session() const {
  return impl_->session;
}

}  // namespace bcnav::hal::dds
