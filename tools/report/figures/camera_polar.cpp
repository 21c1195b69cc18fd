#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "tools/report/figures/figures.hpp"
#include "tools/report/plot/canvas.hpp"
#include "tools/report/plot/polar.hpp"

namespace bcnav::tools::report::figures {

cv::Mat3b camera_polar(const std::vector<CameraSnapshot>& snaps, const std::string& title) {
  constexpr int kSize = 300;
  std::vector<cv::Mat3b> cols;
  for (const auto& s : snaps) {
    cv::Mat3b cam = plot::blank(kSize, kSize, plot::kLightGrey);
    if (!s.image.empty()) {
      cv::Mat3b scaled;
      const double f = std::min(static_cast<double>(kSize - 30) / s.image.cols,
                                static_cast<double>(kSize - 30) / s.image.rows);
      cv::resize(s.image, scaled, {}, f, f, cv::INTER_AREA);
      cam = plot::blank(kSize, kSize);
      scaled.copyTo(cam(cv::Rect((kSize - scaled.cols) / 2, 26, scaled.cols, scaled.rows)));
    } else {
      plot::text(cam, "camera frame not recorded", {kSize / 2, kSize / 2}, plot::Align::kCentre);
    }
    char head[96];
    std::snprintf(head, sizeof head, "t = %.1f s, MSE %.4f", s.t_s, static_cast<double>(s.loss));
    plot::text(cam, head, {kSize / 2, 18}, plot::Align::kCentre, {0.45, 1, plot::kBlack});
    const cv::Mat3b polar = plot::polar_plot(kSize, s.count,
                                             {{s.predicted, plot::kBlue, "predicted (CNN)"},
                                              {s.target, plot::kOrange, "target (laser)"}},
                                             "cells, ahead up, counter-clockwise");
    cols.push_back(plot::vstack({cam, polar}, 4));
  }
  if (cols.empty()) cols.push_back(plot::blank(kSize, 60));
  return plot::with_title(plot::hstack(cols, 16), title,
                          "camera image above the cells it was labelled with (laser) and predicted "
                          "(CNN); cell t at t*360/d degrees counter-clockwise from ahead");
}

}  // namespace bcnav::tools::report::figures
