// The plotting primitives: sizes, tick placement, the colour map's ends, the polar plot's
// orientation (cell 0 ahead = up, counter-clockwise), and that the marks land where asked.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "tools/report/figures/figures.hpp"
#include "tools/report/plot/axes.hpp"
#include "tools/report/plot/canvas.hpp"
#include "tools/report/plot/colormap.hpp"
#include "tools/report/plot/polar.hpp"
#include "tools/report/plot/ticks.hpp"
#include "tools/report/stats.hpp"

namespace bcnav::tools::report::plot {
namespace {

TEST(Canvas, BlankAndStacksHaveTheExpectedSize) {
  const cv::Mat3b a = blank(100, 50), b = blank(30, 80);
  EXPECT_EQ(a.size(), cv::Size(100, 50));
  EXPECT_EQ(a(10, 10), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(hstack({a, b}, 10).size(), cv::Size(140, 80));
  EXPECT_EQ(vstack({a, b}, 10).size(), cv::Size(100, 140));
  const cv::Mat3b t = with_title(a, "title", "subtitle");
  EXPECT_GT(t.rows, a.rows);
  EXPECT_GE(t.cols, a.cols);
}

TEST(Canvas, VerticalTextDrawsInkWithoutErasingTheBackground) {
  cv::Mat3b img = blank(100, 200, kLightGrey);
  vertical_text(img, "label", {50, 100});
  cv::Mat1b grey;
  cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
  double lo = 0, hi = 0;
  cv::minMaxLoc(grey, &lo, &hi);
  EXPECT_LT(lo, 100);                               // ink
  EXPECT_EQ(img(2, 50), cv::Vec3b(225, 225, 225));  // background above the text kept
}

TEST(Ticks, NiceStepsInsideTheRange) {
  const auto t = nice_ticks(0.0, 1.0, 5);
  ASSERT_FALSE(t.empty());
  EXPECT_DOUBLE_EQ(t.front(), 0.0);
  EXPECT_NEAR(t.back(), 1.0, 1e-12);
  EXPECT_NEAR(t[1] - t[0], 0.2, 1e-12);
  EXPECT_TRUE(nice_ticks(1.0, 1.0).empty());
  EXPECT_TRUE(nice_ticks(0.0, NAN).empty());
  EXPECT_EQ(format_tick(0.2, 0.0, 1.0, 5), "0.2");
  EXPECT_EQ(format_tick(2000, 0, 10000), "2000");
}

TEST(Colormap, EndsAreViridisDarkPurpleAndYellow) {
  // BGR of viridis(0) = RGB(68, 1, 84), viridis(1) = RGB(253, 231, 37).
  EXPECT_EQ(viridis(0.0), cv::Vec3b(84, 1, 68));
  EXPECT_EQ(viridis(1.0), cv::Vec3b(37, 231, 253));
  EXPECT_EQ(viridis(-5.0), viridis(0.0));
  EXPECT_EQ(viridis(7.0), viridis(1.0));
  EXPECT_EQ(viridis(NAN), viridis(0.0));
  EXPECT_EQ(viridis(3.0, 2.0, 4.0), viridis(0.5));
  // Brighter as the value grows (what makes it readable in grey).
  auto lum = [](cv::Vec3b c) { return 0.114 * c[0] + 0.587 * c[1] + 0.299 * c[2]; };
  for (int i = 0; i < 10; ++i) EXPECT_LT(lum(viridis(i / 10.0)), lum(viridis((i + 1) / 10.0))) << i;
}

TEST(Colormap, ColourBarPaintsTheBarBottomDarkTopBright) {
  cv::Mat3b img = blank(80, 200);
  colour_bar(img, {0, 0, 80, 200}, 0.0, 1.0, "value");
  // The bar spans rows 6..194 (inside its border); one row in from each end.
  auto near = [](cv::Vec3b a, cv::Vec3b b) {
    return std::abs(a[0] - b[0]) <= 8 && std::abs(a[1] - b[1]) <= 8 && std::abs(a[2] - b[2]) <= 8;
  };
  EXPECT_TRUE(near(img(193, 8), viridis(0.0))) << img(193, 8);
  EXPECT_TRUE(near(img(7, 8), viridis(1.0))) << img(7, 8);
}

TEST(Polar, CellZeroPointsUpAndCellsTurnCounterClockwise) {
  const cv::Point2d c(100, 100);
  const cv::Point2d p0 = polar_point(c, 50, 0, 8, 1.0);
  EXPECT_NEAR(p0.x, 100, 1e-9);
  EXPECT_NEAR(p0.y, 50, 1e-9);                           // up
  const cv::Point2d p2 = polar_point(c, 50, 2, 8, 1.0);  // 90 deg counter-clockwise: left
  EXPECT_NEAR(p2.x, 50, 1e-9);
  EXPECT_NEAR(p2.y, 100, 1e-9);
  const cv::Point2d half = polar_point(c, 50, 4, 8, 0.5);  // behind, half way
  EXPECT_NEAR(half.y, 125, 1e-9);
  EXPECT_NEAR(polar_point(c, 50, 0, 8, 3.0).y, 50, 1e-9);  // clamped to the outer ring
}

TEST(Polar, PlotDrawsTheCurveAboveTheCentreWhenOnlyCellZeroFires) {
  std::vector<float> v(8, 0.0f);
  v[0] = 1.0f;
  const cv::Mat3b img = polar_plot(300, 8, {{v, kBlue, "predicted"}}, "t");
  EXPECT_EQ(img.size(), cv::Size(300, 300));
  // Count blue pixels above and below the centre row of the rings.
  int above = 0, below = 0;
  const cv::Vec3b blue(static_cast<uchar>(kBlue[0]), static_cast<uchar>(kBlue[1]),
                       static_cast<uchar>(kBlue[2]));
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 60; x < img.cols; ++x) {  // the legend's sample line is at the left
      if (img(y, x) == blue) (y < 140 ? above : below) += 1;
    }
  }
  EXPECT_GT(above, 20);
  EXPECT_GT(above, 3 * below);
}

TEST(Axes, MapsDataCornersToThePlotAreaAndClipsLines) {
  cv::Mat3b img = blank(400, 300);
  Axes ax(img, {0, 0, 400, 300}, {0, 10}, {0, 1});
  const cv::Rect a = ax.plot_area();
  EXPECT_EQ(ax.to_px(0, 0), cv::Point(a.x, a.y + a.height - 1));
  EXPECT_EQ(ax.to_px(10, 1), cv::Point(a.x + a.width - 1, a.y));
  const std::vector<double> xs{0, 10}, ys{0.5, 50};  // the second point far above the range
  ax.line(xs, ys, kRed, 1);
  ax.frame();
  for (int x = 0; x < img.cols; ++x) {
    EXPECT_NE(img(2, x), cv::Vec3b(40, 39, 214)) << "line drawn outside the plot area at x " << x;
  }
  const auto r = data_range(std::vector<double>{1, 2, NAN, 3}, 0.0);
  EXPECT_DOUBLE_EQ(r.lo, 1);
  EXPECT_DOUBLE_EQ(r.hi, 3);
}

}  // namespace
}  // namespace bcnav::tools::report::plot

namespace bcnav::tools::report {
namespace {

TEST(Stats, MovingAverageSkipsGaps) {
  const auto m = moving_average({1, 3, NAN, 5}, 2);
  EXPECT_DOUBLE_EQ(m[0], 1);
  EXPECT_DOUBLE_EQ(m[1], 2);
  EXPECT_DOUBLE_EQ(m[2], 2);
  EXPECT_DOUBLE_EQ(m[3], 4);
  EXPECT_DOUBLE_EQ(percentile({3, 1, 2, NAN}, 1.0), 3);
}

TEST(Figures, VariantBarsDrawResultsIncludingUnmeasuredValues) {
  analysis::GroupResult a;
  a.variant = "b8";
  a.episodes = 4;
  a.collision_free = 3;
  a.collision_free_fraction = 0.75;
  a.frames = 100;
  a.mse = 0.02;
  a.front_mse = 0.03;
  a.baseline_mean_mse = 0.05;
  a.contacts_per_100m = 0.5;
  analysis::GroupResult b = a;  // contacts without distance, no frames
  b.variant = "blind";
  b.frames = 0;
  b.contacts_per_100m = INFINITY;
  const cv::Mat3b one = figures::variant_bars({a}, "one");
  const cv::Mat3b two = figures::variant_bars({a, b}, "two");
  ASSERT_FALSE(one.empty());
  EXPECT_GE(two.cols, one.cols);
  EXPECT_GT(one.cols, 3 * 360);  // three panels side by side
  EXPECT_GT(two.rows, 380);      // 380 px panels under a title
}

}  // namespace
}  // namespace bcnav::tools::report
