// The drawing surface of every figure: a white BGR image, text helpers, and stacking of panels
// into one picture. OpenCV's own putText has no alignment or rotation; figures need both (axis
// labels, centred titles), so they live here once.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace bcnav::tools::report::plot {

inline const cv::Scalar kWhite{255, 255, 255};
inline const cv::Scalar kBlack{0, 0, 0};
inline const cv::Scalar kGrey{150, 150, 150};
inline const cv::Scalar kLightGrey{225, 225, 225};
// Two colours that stay distinct for colour-blind readers (blue / orange), BGR.
inline const cv::Scalar kBlue{180, 119, 31};
inline const cv::Scalar kOrange{14, 127, 255};
inline const cv::Scalar kRed{40, 39, 214};
inline const cv::Scalar kGreen{44, 160, 44};

cv::Mat3b blank(int width, int height, const cv::Scalar& colour = kWhite);

enum class Align { kLeft, kCentre, kRight };

struct TextStyle {
  double scale = 0.45;
  int thickness = 1;
  cv::Scalar colour = kBlack;
};

cv::Size text_size(const std::string& text, const TextStyle& style = {});
// `anchor` is the text's baseline point on the side given by `align`.
void text(cv::Mat3b& img, const std::string& s, cv::Point anchor, Align align = Align::kLeft,
          const TextStyle& style = {});
// Text turned 90 degrees counter-clockwise (a y-axis label), centred on `centre`.
void vertical_text(cv::Mat3b& img, const std::string& s, cv::Point centre,
                   const TextStyle& style = {});

// Panels side by side (top-aligned) or stacked (left-aligned), `gap` pixels of background
// between them; differing sizes are padded with white.
cv::Mat3b hstack(const std::vector<cv::Mat3b>& panels, int gap = 10);
cv::Mat3b vstack(const std::vector<cv::Mat3b>& panels, int gap = 10);
// A title band (and an optional smaller subtitle) above `body`.
cv::Mat3b with_title(const cv::Mat3b& body, const std::string& title,
                     const std::string& subtitle = {});

}  // namespace bcnav::tools::report::plot
