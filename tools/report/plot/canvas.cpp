#include "tools/report/plot/canvas.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>

namespace bcnav::tools::report::plot {

namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

// The one place ink is put: every text, upright or turned, in the same font, with `origin` the
// left end of its baseline.
void put_text(cv::Mat3b& img, const std::string& s, cv::Point origin, const TextStyle& style) {
  cv::putText(img, s, origin, kFont, style.scale, style.colour, style.thickness, cv::LINE_AA);
}

}  // namespace

cv::Mat3b blank(int width, int height, const cv::Scalar& colour) {
  return cv::Mat3b(std::max(height, 1), std::max(width, 1),
                   cv::Vec3b(static_cast<uchar>(colour[0]), static_cast<uchar>(colour[1]),
                             static_cast<uchar>(colour[2])));
}

cv::Size text_size(const std::string& s, const TextStyle& style) {
  int baseline = 0;
  return cv::getTextSize(s, kFont, style.scale, style.thickness, &baseline);
}

void text(cv::Mat3b& img, const std::string& s, cv::Point anchor, Align align,
          const TextStyle& style) {
  const cv::Size sz = text_size(s, style);
  if (align == Align::kCentre) anchor.x -= sz.width / 2;
  if (align == Align::kRight) anchor.x -= sz.width;
  put_text(img, s, anchor, style);
}

void vertical_text(cv::Mat3b& img, const std::string& s, cv::Point centre, const TextStyle& style) {
  // Draw horizontally on a scratch image, then rotate it into place: putText cannot rotate.
  const cv::Size sz = text_size(s, style);
  cv::Mat3b scratch = blank(sz.width + 4, sz.height + 8);
  put_text(scratch, s, {2, sz.height + 2}, style);
  cv::Mat3b rotated;
  cv::rotate(scratch, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  cv::Rect r(centre.x - rotated.cols / 2, centre.y - rotated.rows / 2, rotated.cols, rotated.rows);
  const cv::Rect clipped = r & cv::Rect(0, 0, img.cols, img.rows);
  if (clipped.empty()) return;
  const cv::Rect src(clipped.x - r.x, clipped.y - r.y, clipped.width, clipped.height);
  // Only the ink: a white scratch background must not erase what is under it.
  cv::Mat1b mask;
  cv::cvtColor(rotated(src), mask, cv::COLOR_BGR2GRAY);
  cv::threshold(mask, mask, 250, 255, cv::THRESH_BINARY_INV);
  rotated(src).copyTo(img(clipped), mask);
}

namespace {

enum class Along { kX, kY };

// Panels one after the other along x (side by side) or y (stacked), each at 0 on the other
// axis: side by side aligns their tops, stacked their left edges.
cv::Mat3b stack(const std::vector<cv::Mat3b>& panels, int gap, Along along) {
  const bool x = along == Along::kX;
  int length = 0, breadth = 0;
  for (const auto& p : panels) {
    length += x ? p.cols : p.rows;
    breadth = std::max(breadth, x ? p.rows : p.cols);
  }
  if (!panels.empty()) length += gap * static_cast<int>(panels.size() - 1);
  cv::Mat3b out = x ? blank(length, breadth) : blank(breadth, length);
  int at = 0;
  for (const auto& p : panels) {
    if (!p.empty())
      p.copyTo(out(x ? cv::Rect(at, 0, p.cols, p.rows) : cv::Rect(0, at, p.cols, p.rows)));
    at += (x ? p.cols : p.rows) + gap;
  }
  return out;
}

}  // namespace

cv::Mat3b hstack(const std::vector<cv::Mat3b>& panels, int gap) {
  return stack(panels, gap, Along::kX);
}

cv::Mat3b vstack(const std::vector<cv::Mat3b>& panels, int gap) {
  return stack(panels, gap, Along::kY);
}

cv::Mat3b with_title(const cv::Mat3b& body, const std::string& title, const std::string& subtitle) {
  const TextStyle big{0.7, 2, kBlack};
  const TextStyle small{0.45, 1, {80, 80, 80}};
  const int band = subtitle.empty() ? 40 : 62;
  const int w = std::max(
      {body.cols, text_size(title, big).width + 20, text_size(subtitle, small).width + 20});
  cv::Mat3b out = blank(w, body.rows + band);
  text(out, title, {w / 2, 28}, Align::kCentre, big);
  if (!subtitle.empty()) text(out, subtitle, {w / 2, 52}, Align::kCentre, small);
  body.copyTo(out(cv::Rect((w - body.cols) / 2, band, body.cols, body.rows)));
  return out;
}

}  // namespace bcnav::tools::report::plot
