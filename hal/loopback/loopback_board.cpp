#include "hal/loopback/loopback_board.hpp"

#include <cmath>
#include <cstring>
#include <mutex>
#include <span>
#include <thread>

#include "hal/common/clocks.hpp"
#include "hal/common/mailbox_drivers.hpp"
#include "sim_backend/simulation/simulation.hpp"

namespace bcnav::hal::loopback {

namespace {

class AlwaysConnected final : public Link {
 public:
  LinkState state() override { return LinkState::kConnected; }
};

sim::SimConfig sim_config(const LoopbackBoardOptions& o) {
  sim::SimConfig config;
  config.world = o.world;
  config.spawn = o.spawn;
  config.seed = o.seed;
  if (o.camera_width > 0) config.camera.width = o.camera_width;
  if (o.camera_height > 0) config.camera.height = o.camera_height;
  return config;
}

}  // namespace

struct LoopbackBoard::Impl {
  Impl(const sim::SimConfig& config, std::chrono::milliseconds patience_ms)
      : simulation(config),
        patience(patience_ms),
        clock(patience_ms),
        scanner(scans),
        camera(frames),
        pose(poses),
        contact(contacts),
        drive(commands, command_ready),
        telemetry(activations, status, telemetry_ready) {
    thread = std::thread([this] { run(); });
  }

  ~Impl() {
    request_stop();
    if (thread.joinable()) thread.join();
  }

  void request_stop() {
    stopping.store(true);
    command_ready.notify();
    clock.request_stop();
  }

  // The simulation thread: one iteration per control period.
  void run() {
    std::uint64_t seen = 0;
    std::uint64_t scan_seq = 0, frame_seq = 0, pose_seq = 0, contact_seq = 0;
    sim::RobotState previous = simulation.state();
    while (!stopping.load()) {
      const std::int64_t stamp = simulation.stamp_ns();
      sense(stamp, scan_seq, frame_seq, pose_seq);
      clock.reached(stamp, simulation.tick(), simulation.period_ns());

      // Wait for the command that answers this tick.
      DriveCommand cmd;
      bool answered = false;
      while (!answered && !stopping.load()) {
        seen = command_ready.wait(seen, patience);
        if (commands.acquire() && commands.front().stamp_ns == stamp) {
          cmd = commands.front();
          answered = true;
        }
      }
      if (!answered) break;
      if (cmd.stop || !std::isfinite(cmd.linear_mps) || !std::isfinite(cmd.angular_rps)) {
        simulation.command(0.0, 0.0);
      } else {
        simulation.command(cmd.linear_mps, cmd.angular_rps);
      }
      simulation.advance();
      publish_contacts(contact_seq);

      const sim::RobotState now = simulation.state();
      std::lock_guard lock(stats_mutex);
      stats.ticks = simulation.tick();
      stats.contacts = simulation.contacts_total();
      stats.distance_m += std::hypot(now.pose.x - previous.pose.x, now.pose.y - previous.pose.y);
      previous = now;
    }
  }

  void sense(std::int64_t stamp, std::uint64_t& scan_seq, std::uint64_t& frame_seq,
             std::uint64_t& pose_seq) {
    const sim::RobotState st = simulation.state();
    const std::uint64_t tick = simulation.tick();
    const bool faulty = tick >= faults.from_tick.load() && tick < faults.until_tick.load();
    if (!(faulty && faults.freeze_scan.load())) {
      ScanData& s = scans.back();
      const auto& lc = simulation.laser().config();
      s.stamp_ns = stamp;
      s.seq = scan_seq++;
      s.angle_min_rad = 0.0f;
      s.angle_increment_rad = static_cast<float>(simulation.laser().angle_increment());
      s.range_min_m = static_cast<float>(lc.range_min_m);
      s.range_max_m = static_cast<float>(lc.range_max_m);
      s.count = static_cast<std::uint32_t>(lc.rays);
      simulation.scan(std::span<float>(s.ranges_m.data(), s.count));
      if (faulty && faults.nan_range.load()) s.ranges_m[0] = std::nanf("");
      if (faulty && faults.negative_range.load()) s.ranges_m[0] = -1.0f;
      scans.publish();
    }
    PoseData& p = poses.back();
    p.stamp_ns = stamp;
    p.seq = pose_seq++;
    p.x_m = st.pose.x;
    p.y_m = st.pose.y;
    p.yaw_rad = st.pose.yaw;
    p.forward_mps = st.forward_mps;
    p.yaw_rate_rps = st.yaw_rate_rps;
    poses.publish();
    if (simulation.camera_due() && !(faulty && faults.freeze_camera.load())) {
      ImageData& f = frames.back();
      const auto& cc = simulation.camera().config();
      f.stamp_ns = stamp;
      f.seq = frame_seq++;
      f.hfov_rad = static_cast<float>(cc.hfov_rad);
      f.width = static_cast<std::uint16_t>(cc.width);
      f.height = static_cast<std::uint16_t>(cc.height);
      f.step_bytes = static_cast<std::uint16_t>(cc.width * 3);
      f.encoding = PixelEncoding::kRgb8;
      simulation.render(std::span<std::uint8_t>(f.data.data(), simulation.camera().bytes()));
      if (faulty && faults.small_frame.load()) {
        f.width = static_cast<std::uint16_t>(f.width / 2);
        f.height = static_cast<std::uint16_t>(f.height / 2);
        f.step_bytes = static_cast<std::uint16_t>(f.width * 3);
      }
      frames.publish();
    }
  }

  void publish_contacts(std::uint64_t& contact_seq) {
    const auto& reports = simulation.contacts();
    if (reports.empty()) return;
    ContactData& c = contacts.back();
    c = last_contact;
    for (const sim::ContactReport& r : reports) {
      c.seq = contact_seq++;
      c.touching = r.phase != sim::ContactPhase::kEnd;
      c.normal_x = r.normal.x();
      c.normal_y = r.normal.y();
    }
    c.stamp_ns = simulation.stamp_ns();
    c.contacts_total = simulation.contacts_total();
    last_contact = c;
    contacts.publish();
  }

  sim::Simulation simulation;
  std::chrono::milliseconds patience;
  LockstepClock clock;
  Latest<ScanData> scans;
  Latest<ImageData> frames;
  Latest<PoseData> poses;
  Latest<ContactData> contacts;
  ContactData last_contact;
  Latest<DriveCommand> commands;
  Notifier command_ready;
  Latest<ActivationsData> activations;
  Latest<StatusData> status;
  Notifier telemetry_ready;
  LatestScanner scanner;
  LatestCamera camera;
  LatestPose pose;
  LatestContact contact;
  LatestDrive drive;
  LatestTelemetry telemetry;
  AlwaysConnected link;
  InjectedFaults faults;
  std::atomic<bool> stopping{false};

  mutable std::mutex stats_mutex;
  LoopbackStats stats;

  std::thread thread;  // last: starts after everything above exists
};

LoopbackBoard::LoopbackBoard(const LoopbackBoardOptions& options)
    : LoopbackBoard(sim_config(options), options.patience) {}

LoopbackBoard::LoopbackBoard(const sim::SimConfig& config, std::chrono::milliseconds patience)
    : impl_(std::make_unique<Impl>(config, patience)) {}

LoopbackBoard::~LoopbackBoard() = default;

Board LoopbackBoard::board() {
  Impl& i = *impl_;
  return Board{i.clock, i.scanner, i.camera, i.pose, i.contact, i.drive, i.telemetry, i.link};
}

void LoopbackBoard::stop() {
  impl_->request_stop();
}

InjectedFaults& LoopbackBoard::faults() {
  return impl_->faults;
}

LoopbackStats LoopbackBoard::stats() const {
  std::lock_guard lock(impl_->stats_mutex);
  return impl_->stats;
}

}  // namespace bcnav::hal::loopback
