// A few camera frames of a recording with the activations the controller published for them:
// the controller stamps bcnav/activations with the stamp of the image it predicted from, so a
// frame and its cells pair exactly by stamp.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace bcnav::tools::report {

struct CameraSnapshot {
  double t_s = 0;   // from the first activations message of the recording
  cv::Mat3b image;  // BGR, as recorded (empty when the frame was not found)
  int count = 0;
  std::vector<float> predicted, target;
  float loss = 0;
};

// `n` snapshots evenly spaced over the recording's activations messages. Throws
// std::runtime_error naming the file when it cannot be read.
std::vector<CameraSnapshot> read_snapshots(const std::string& recording, int n);

}  // namespace bcnav::tools::report
