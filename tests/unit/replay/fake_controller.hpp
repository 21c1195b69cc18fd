// A stand-in for the controller's loop over a hal::Board in lockstep: sleeps to each tick,
// reads every sensor, and answers with a command derived from what it read (linear = pose x,
// angular = the scan's first range), so a sample delivered at the wrong tick changes the
// command. Records what each tick saw.
#pragma once

#include <cstdint>
#include <vector>

#include "hal/board.hpp"

namespace bcnav::test {

struct SeenTick {
  std::int64_t now_ns = 0;
  bool scan = false, camera = false, pose = false, contact = false;
  std::int64_t scan_stamp = -1, camera_stamp = -1, pose_stamp = -1;
  std::uint32_t contacts_total = 0;
  bool touching = false;
};

struct FakeRun {
  std::vector<SeenTick> ticks;
  bool timed_out = false;
};

inline FakeRun run_fake_controller(hal::Board& b, std::size_t max_ticks = 10'000) {
  FakeRun run;
  run.ticks.reserve(max_ticks);
  hal::ScanData scan;
  hal::PoseData pose;
  hal::ContactData contact;
  auto image = std::make_unique<hal::ImageData>();
  std::int64_t deadline = 0;
  while (run.ticks.size() < max_ticks) {
    const hal::Wake w = b.clock.sleep_until(deadline);
    if (w == hal::Wake::kStopped) break;
    if (w == hal::Wake::kTimedOut) {
      run.timed_out = true;
      break;
    }
    SeenTick t;
    t.now_ns = b.clock.now_ns();
    t.scan = b.scanner.read(scan);
    t.camera = b.camera.read(*image);
    t.pose = b.pose.read(pose);
    t.contact = b.contact.read(contact);
    if (t.scan) t.scan_stamp = scan.stamp_ns;
    if (t.camera) t.camera_stamp = image->stamp_ns;
    if (t.pose) t.pose_stamp = pose.stamp_ns;
    t.contacts_total = contact.contacts_total;
    t.touching = contact.touching;
    hal::DriveCommand c;
    c.stamp_ns = t.now_ns;
    c.linear_mps = pose.x_m;
    c.angular_rps = static_cast<double>(scan.ranges_m[0]);
    b.drive.write(c);
    run.ticks.push_back(t);
    deadline = t.now_ns + b.clock.period_ns();
  }
  return run;
}

}  // namespace bcnav::test
