#include "tools/report/camera_frames.hpp"

#include <algorithm>
#include <map>
#include <opencv2/imgproc.hpp>

#include "bcnav_msgs/ActivationsPubSubTypes.h"
#include "bcnav_msgs/CameraFramePubSubTypes.h"
#include "hal/replay/cdr_decode.hpp"
#include "hal/replay/mcap_source.hpp"

namespace bcnav::tools::report {

std::vector<CameraSnapshot> read_snapshots(const std::string& recording, int n) {
  hal::replay::McapSource source(recording);
  // Pass 1: the activations (small); pass 2 decodes only the camera frames picked from them.
  // Two passes keep at most n images in memory for recordings of any length.
  struct Act {
    std::int64_t stamp;
    CameraSnapshot snap;
  };
  std::vector<Act> acts;
  msg::ActivationsPubSubType act_type;
  msg::Activations a;
  source.read([&](const hal::replay::RecordedMessage& m) {
    if (m.topic != "bcnav/activations") return true;
    hal::replay::decode_cdr(act_type, recording, m, a);
    Act x{a.header().stamp_ns(), {}};
    x.snap.count = std::min<int>(a.count(), 24);
    x.snap.predicted.assign(a.predicted().begin(), a.predicted().begin() + x.snap.count);
    x.snap.target.assign(a.target().begin(), a.target().begin() + x.snap.count);
    x.snap.loss = a.loss();
    acts.push_back(std::move(x));
    return true;
  });
  std::vector<CameraSnapshot> out;
  if (acts.empty() || n <= 0) return out;
  const std::int64_t t0 = acts.front().stamp;
  std::map<std::int64_t, std::size_t> wanted;  // stamp -> index in out
  for (int i = 0; i < n; ++i) {
    // Centres of n equal slices: avoids the very first frame (often before the robot moved).
    const auto k =
        std::min(acts.size() - 1,
                 static_cast<std::size_t>((i + 0.5) * static_cast<double>(acts.size()) / n));
    if (wanted.contains(acts[k].stamp)) continue;
    wanted[acts[k].stamp] = out.size();
    CameraSnapshot s = acts[k].snap;
    s.t_s = static_cast<double>(acts[k].stamp - t0) * 1e-9;
    out.push_back(std::move(s));
  }
  hal::replay::McapSource again(recording);
  msg::CameraFramePubSubType cam_type;
  auto f = std::make_unique<msg::CameraFrame>();  // 192 KiB: not on the stack
  again.read([&](const hal::replay::RecordedMessage& m) {
    if (m.topic != "bcnav/camera") return true;
    hal::replay::decode_cdr(cam_type, recording, m, *f);
    const auto it = wanted.find(f->header().stamp_ns());
    if (it == wanted.end()) return true;
    const int w = f->width(), h = f->height(), step = f->step_bytes();
    const bool rgb = f->encoding() == msg::ENCODING_RGB8;
    const int bpp = rgb ? 3 : 1;
    if (w <= 0 || h <= 0 || step < w * bpp ||
        static_cast<std::size_t>(step) * h > f->data().size()) {
      return true;  // a malformed frame is left out; its snapshot shows no image
    }
    cv::Mat raw(h, w, rgb ? CV_8UC3 : CV_8UC1, f->data().data(), static_cast<std::size_t>(step));
    cv::Mat3b bgr;
    cv::cvtColor(raw, bgr, rgb ? cv::COLOR_RGB2BGR : cv::COLOR_GRAY2BGR);
    out[it->second].image = bgr;  // cvtColor copied out of the message
    return true;
  });
  return out;
}

}  // namespace bcnav::tools::report
