// bcnav-drive-script: drives bcnav-sim in lockstep with a scripted sequence of velocity
// commands, and prints what it receives from the simulation over DDS. The README's first
// demo, and a quick way to check that a simulation is alive and answering.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "bcnav_msgs/CameraFrame.h"
#include "hal/common/stop_signal.hpp"
#include "tools/drive_script/lockstep_peer.hpp"

namespace {

struct Segment {
  double seconds;
  double linear_mps;
  double angular_rps;
};

// A lap that stays inside a 3 m radius of the start: out, turn, back, turn, and a spin.
const std::vector<Segment> kSquare = {
    {3.0, 0.5, 0.0},        {2.0, 0.0, M_PI / 4.0}, {3.0, 0.5, 0.0},
    {2.0, 0.0, M_PI / 4.0}, {3.0, 0.5, 0.0},        {2.0, 0.0, M_PI / 4.0},
    {3.0, 0.5, 0.0},        {2.0, 0.0, M_PI / 4.0}, {4.0, 0.0, M_PI / 2.0},
};

Segment command_at(double t) {
  double total = 0.0;
  for (const Segment& s : kSquare) total += s.seconds;
  double phase = std::fmod(t, total);
  for (const Segment& s : kSquare) {
    if (phase < s.seconds) return s;
    phase -= s.seconds;
  }
  return kSquare.back();
}

bool save_frame(const bcnav::msg::CameraFrame& f, const std::string& path) {
  cv::Mat rgb(f.height(), f.width(), CV_8UC3, const_cast<std::uint8_t*>(f.data().data()),
              f.step_bytes());
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return cv::imwrite(path, bgr);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bcnav-drive-script: a scripted lockstep driver for bcnav-sim"};
  int domain = 0;
  double duration = 20.0;
  double print_every = 1.0;
  double timeout_s = 10.0;
  std::string camera_png;
  app.add_option("--domain", domain, "DDS domain id")->capture_default_str();
  app.add_option("--duration", duration, "simulated seconds to drive")->capture_default_str();
  app.add_option("--print-every", print_every, "simulated seconds between lines")
      ->capture_default_str();
  app.add_option("--timeout", timeout_s, "wall seconds to wait for a tick before giving up")
      ->capture_default_str();
  app.add_option("--camera-png", camera_png, "write the last camera frame received to this PNG");
  CLI11_PARSE(app, argc, argv);

  bcnav::hal::install_stop_signals();

  bcnav::tools::LockstepPeer peer({.domain = domain});
  bcnav::tools::TickSamples s;
  bcnav::msg::CameraFrame last_frame;
  bool have_frame = false;
  double next_print = 0.0;
  std::printf("[drive-script] waiting for bcnav-sim on domain %d\n", domain);
  std::fflush(stdout);
  while (!bcnav::hal::stop_requested()) {
    if (!peer.next(s, std::chrono::milliseconds(static_cast<long>(timeout_s * 1000)))) {
      std::fprintf(stderr, "[drive-script] no tick from bcnav-sim within %.1f s on domain %d\n",
                   timeout_s, domain);
      return 1;
    }
    const double t = static_cast<double>(s.tick.header().stamp_ns()) * 1e-9;
    const double period = static_cast<double>(s.tick.period_ns()) * 1e-9;
    if (t + period >= duration - 1e-9) {
      // The last period of the drive: stop the robot, answer and leave.
      peer.answer(s.tick.tick(), 0.0, 0.0, true);
      break;
    }
    const Segment cmd = command_at(t);
    peer.answer(s.tick.tick(), cmd.linear_mps, cmd.angular_rps);
    if (s.has_camera) {
      last_frame = s.camera;
      have_frame = true;
    }
    for (const auto& c : s.contacts) {
      std::printf(
          "[drive-script] t=%6.2fs CONTACT phase %u surface %u at (%.2f, %.2f) normal "
          "(%.2f, %.2f) depth %.1f mm\n",
          t, c.phase(), c.surface_id(), c.point_x_m(), c.point_y_m(), c.normal_x(), c.normal_y(),
          c.depth_m() * 1e3);
    }
    if (t + 1e-9 >= next_print) {
      next_print = t + print_every;
      const auto& r = s.scan.ranges_m();
      const std::uint32_t n = s.scan.count();
      float nearest = s.scan.range_max_m();
      for (std::uint32_t i = 0; i < n; ++i) nearest = std::min(nearest, r[i]);
      double mean_rgb[3] = {0, 0, 0};
      if (have_frame) {
        const std::size_t px = static_cast<std::size_t>(last_frame.width()) * last_frame.height();
        for (std::size_t i = 0; i < px; ++i) {
          for (int c = 0; c < 3; ++c)
            mean_rgb[c] += last_frame.data()[i * 3 + static_cast<std::size_t>(c)];
        }
        for (double& m : mean_rgb) m /= static_cast<double>(px);
      }
      std::printf(
          "[drive-script] t=%6.2fs tick %-5llu scan %u rays (front %.2f m, nearest %.2f m) "
          "pose (%.2f, %.2f, %.0fdeg) camera %ux%u mean RGB (%.0f %.0f %.0f) -> cmd v=%.2f "
          "w=%.2f\n",
          t, static_cast<unsigned long long>(s.tick.tick()), n, n > 0 ? r[0] : 0.0f, nearest,
          s.pose.x_m(), s.pose.y_m(), s.pose.yaw_rad() * 180.0 / M_PI,
          have_frame ? last_frame.width() : 0u, have_frame ? last_frame.height() : 0u, mean_rgb[0],
          mean_rgb[1], mean_rgb[2], cmd.linear_mps, cmd.angular_rps);
      std::fflush(stdout);
    }
  }
  const auto st = peer.stats();
  std::printf(
      "[drive-script] received %llu ticks (%llu republished, %llu skipped, %llu seq gaps), "
      "%llu scans, %llu poses, %llu frames, %llu contact samples\n",
      static_cast<unsigned long long>(st.ticks), static_cast<unsigned long long>(st.repeated_ticks),
      static_cast<unsigned long long>(st.skipped_ticks),
      static_cast<unsigned long long>(st.seq_gaps), static_cast<unsigned long long>(st.scans),
      static_cast<unsigned long long>(st.poses), static_cast<unsigned long long>(st.frames),
      static_cast<unsigned long long>(st.contacts));
  if (!camera_png.empty() && have_frame) {
    if (!save_frame(last_frame, camera_png)) {
      std::fprintf(stderr, "[drive-script] cannot write %s\n", camera_png.c_str());
      return 1;
    }
    std::printf("[drive-script] wrote the last camera frame received over DDS to %s\n",
                camera_png.c_str());
  }
  return 0;
}
