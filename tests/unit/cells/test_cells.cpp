// Spatial cells against values worked by hand (not recomputed with the library's formulas).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "firmware_like/cells/cells.hpp"

namespace bcnav::fw::cells {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

// n rays over 360 degrees from angle 0, all reading `far` except those set afterwards.
std::vector<float> open_scan(int n, float far = 10.0f) {
  return std::vector<float>(static_cast<std::size_t>(n), far);
}
ScanView view(const std::vector<float>& r) {
  return ScanView{r, 0.0f, 2.0f * kPi / static_cast<float>(r.size()), 10.0f};
}

TEST(CellKind, CountsNamesAndWireValues) {
  EXPECT_EQ(cell_count(CellKind::kB8), 8);
  EXPECT_EQ(cell_count(CellKind::kB12), 12);
  EXPECT_EQ(cell_count(CellKind::kB24), 24);
  EXPECT_EQ(cell_count(CellKind::kG24), 24);
  EXPECT_EQ(cell_count(CellKind::kHd12), 12);
  EXPECT_EQ(static_cast<int>(CellKind::kB8), 1);
  EXPECT_EQ(static_cast<int>(CellKind::kHd12), 5);
  for (const char* name : {"b8", "b12", "b24", "g24", "hd12"}) {
    const auto k = parse_cell_kind(name);
    ASSERT_TRUE(k.has_value()) << name;
    EXPECT_STREQ(to_string(*k), name);
  }
  EXPECT_FALSE(parse_cell_kind("b16").has_value());
  EXPECT_FALSE(parse_cell_kind("").has_value());
  EXPECT_TRUE(is_boundary(CellKind::kB12));
  EXPECT_FALSE(is_boundary(CellKind::kG24));
  EXPECT_FALSE(is_boundary(CellKind::kHd12));
  EXPECT_EQ(parse_range_sampling("sector-min"), RangeSampling::kSectorMin);
  EXPECT_EQ(parse_range_sampling("ray"), RangeSampling::kRay);
  EXPECT_STREQ(to_string(RangeSampling::kSectorMin), "sector-min");
  EXPECT_FALSE(parse_range_sampling("min").has_value());
}

TEST(Boundary, ActivationByHand) {
  EXPECT_FLOAT_EQ(boundary_activation(1.0f), 1.0f);
  EXPECT_FLOAT_EQ(boundary_activation(2.0f), 1.0f);  // L = sqrt(k) is still saturated
  EXPECT_FLOAT_EQ(boundary_activation(4.0f), 0.25f);
  EXPECT_FLOAT_EQ(boundary_activation(3.0f), 0.44444445f);   // 4/9
  EXPECT_FLOAT_EQ(boundary_activation(1.0f, 0.25f), 0.25f);  // k = 0.25: 0.25 / 1
  EXPECT_FLOAT_EQ(boundary_activation(std::nanf("")), 1.0f);
}

TEST(Boundary, WallAheadAndToTheLeft) {
  for (auto [dist, expect] : {std::pair{1.0f, 1.0f}, {4.0f, 0.25f}, {3.0f, 0.44444445f}}) {
    auto r = open_scan(24);
    r[0] = dist;  // ray 0 = straight ahead
    std::array<float, 8> out{};
    ASSERT_TRUE(boundary_cells(view(r), 8, 4.0f, RangeSampling::kRay, out));
    EXPECT_FLOAT_EQ(out[0], expect) << dist;
    EXPECT_FLOAT_EQ(out[4], 0.04f);  // 10 m behind: 4 / 100
  }
  // Left = +90 deg = ray 6 of 24 = cell d/4.
  for (int d : {8, 12, 24}) {
    auto r = open_scan(24);
    r[6] = 1.5f;
    std::array<float, 24> out{};
    ASSERT_TRUE(boundary_cells(view(r), d, 4.0f, RangeSampling::kRay, out));
    for (int t = 0; t < d; ++t) {
      EXPECT_FLOAT_EQ(out[static_cast<std::size_t>(t)], t == d / 4 ? 1.0f : 0.04f)
          << "d " << d << " cell " << t;
    }
  }
}

TEST(Boundary, NearestRayWhenScanAndCellsDiffer) {
  // 36 rays (10 deg) and 8 cells: cell 1 at 45 deg lies between rays 4 (40) and 5 (50); the
  // tie goes to ray 4. Cell 3 at 135 deg: rays 13 (130) / 14 (140) -> 13.
  auto r = open_scan(36);
  r[4] = 1.0f;
  r[5] = 3.0f;
  r[13] = 4.0f;
  std::array<float, 8> dist{};
  ASSERT_TRUE(cell_distances(view(r), 8, RangeSampling::kRay, dist));
  EXPECT_FLOAT_EQ(dist[1], 1.0f);
  EXPECT_FLOAT_EQ(dist[3], 4.0f);
  // A scan starting at -180 deg: ray 0 points backwards, ray 12 (of 24) straight ahead.
  auto s = open_scan(24);
  s[12] = 2.5f;
  const ScanView v{s, -kPi, 2.0f * kPi / 24.0f, 10.0f};
  ASSERT_TRUE(cell_distances(v, 8, RangeSampling::kRay, dist));
  EXPECT_FLOAT_EQ(dist[0], 2.5f);
  EXPECT_FLOAT_EQ(dist[4], 10.0f);
}

TEST(Boundary, SectorMinSeesAThinObstacleThatRayMisses) {
  // A pole 1 m away at 7 deg: between ray 0 (0 deg) and ray 1 (15 deg) of a 24-ray scan, so
  // the 24-ray scan never sees it. A 360-ray scan (1 deg) has it on ray 7.
  auto dense = open_scan(360);
  dense[7] = 1.0f;
  std::array<float, 24> ray{};
  std::array<float, 24> sector{};
  ASSERT_TRUE(boundary_cells(view(dense), 24, 4.0f, RangeSampling::kRay, ray));
  ASSERT_TRUE(boundary_cells(view(dense), 24, 4.0f, RangeSampling::kSectorMin, sector));
  // Cell 0 of 24 covers [-7.5, 7.5) deg: the pole at 7 deg is in it.
  EXPECT_FLOAT_EQ(ray[0], 0.04f);
  EXPECT_FLOAT_EQ(sector[0], 1.0f);
  for (std::size_t t = 1; t < 24; ++t) {
    EXPECT_FLOAT_EQ(sector[t], 0.04f) << t;
  }
}

TEST(Boundary, SectorMinHalfOpenAndWrapsAroundZero) {
  // 8 cells of 45 deg: cell 0 covers [-22.5, 22.5). On a 360-ray scan, ray 338 (-22 deg) and
  // ray 22 (22 deg) are in cell 0; ray 23 (23 deg) belongs to cell 1.
  std::array<float, 8> dist{};
  {
    auto r = open_scan(360);
    r[338] = 1.25f;
    ASSERT_TRUE(cell_distances(view(r), 8, RangeSampling::kSectorMin, dist));
    EXPECT_FLOAT_EQ(dist[0], 1.25f);
    EXPECT_FLOAT_EQ(dist[7], 10.0f);
  }
  {
    auto r = open_scan(360);
    r[22] = 1.5f;
    r[23] = 0.5f;
    ASSERT_TRUE(cell_distances(view(r), 8, RangeSampling::kSectorMin, dist));
    EXPECT_FLOAT_EQ(dist[0], 1.5f);
    EXPECT_FLOAT_EQ(dist[1], 0.5f);
  }
  {
    // A ray exactly on a boundary: 24 rays (15 deg) and 12 cells (30 deg): ray 1 at 15 deg
    // starts cell 1's sector [15, 45), ray 23 at 345 deg = -15 deg is inside cell 0's.
    auto r = open_scan(24);
    r[1] = 0.7f;
    r[23] = 0.9f;
    std::array<float, 12> d12{};
    ASSERT_TRUE(cell_distances(view(r), 12, RangeSampling::kSectorMin, d12));
    EXPECT_FLOAT_EQ(d12[0], 0.9f);
    EXPECT_FLOAT_EQ(d12[1], 0.7f);
    EXPECT_FLOAT_EQ(d12[11], 10.0f);
  }
  {
    // Sparser than the cells: 8 rays, 24 cells; empty sectors fall back to the nearest ray.
    auto r = open_scan(8);
    r[0] = 1.0f;
    std::array<float, 24> d24{};
    ASSERT_TRUE(cell_distances(view(r), 24, RangeSampling::kSectorMin, d24));
    EXPECT_FLOAT_EQ(d24[0], 1.0f);
    EXPECT_FLOAT_EQ(d24[1], 1.0f);   // 15 deg: nearest is ray 0 (0 deg), not ray 1 (45)
    EXPECT_FLOAT_EQ(d24[23], 1.0f);  // -15 deg
    EXPECT_FLOAT_EQ(d24[2], 10.0f);  // 30 deg: ray 1 (45 deg) is nearer
  }
}

TEST(Boundary, BadInputsReturnFalse) {
  auto r = open_scan(24);
  std::array<float, 8> out{};
  std::array<float, 7> small{};
  EXPECT_FALSE(boundary_cells(view(r), 8, 4.0f, RangeSampling::kRay, small));
  EXPECT_FALSE(boundary_cells(view(r), 0, 4.0f, RangeSampling::kRay, out));
  const std::vector<float> none;
  EXPECT_FALSE(
      boundary_cells(ScanView{none, 0.0f, 0.1f, 10.0f}, 8, 4.0f, RangeSampling::kRay, out));
  EXPECT_FALSE(boundary_cells(ScanView{r, 0.0f, 0.0f, 10.0f}, 8, 4.0f, RangeSampling::kRay, out));
  // NaN and negative rays: no return and touching.
  r[0] = std::nanf("");
  r[6] = -1.0f;
  ASSERT_TRUE(cell_distances(view(r), 8, RangeSampling::kRay, out));
  EXPECT_FLOAT_EQ(out[0], 10.0f);
  EXPECT_FLOAT_EQ(out[2], 0.0f);
}

TEST(HeadDirection, ByHand) {
  std::array<float, 12> hd{};
  ASSERT_TRUE(head_direction_cells(kPi / 2.0, hd));  // heading North
  EXPECT_NEAR(hd[3], 1.0f, 1e-6f);
  EXPECT_NEAR(hd[9], 0.0f, 1e-6f);
  EXPECT_NEAR(hd[0], 0.5f, 1e-6f);
  EXPECT_NEAR(hd[6], 0.5f, 1e-6f);
  EXPECT_NEAR(hd[2], 0.9330127f, 1e-6f);       // 60 deg: (cos 30 + 1) / 2
  ASSERT_TRUE(head_direction_cells(0.0, hd));  // East
  EXPECT_NEAR(hd[0], 1.0f, 1e-6f);
  EXPECT_NEAR(hd[4], 0.25f, 1e-6f);  // 120 deg: (-0.5 + 1) / 2
  std::array<float, 11> small{};
  EXPECT_FALSE(head_direction_cells(0.0, small));
}

TEST(Grid, KnownPhases) {
  std::array<float, 24> g{};
  ASSERT_TRUE(grid_cells(0.0, 0.0, g));
  // At the origin G_t = 0.5 sin^2(t pi/4) + 0.5.
  EXPECT_NEAR(g[0], 0.5f, 1e-6f);   // sin 0 = 0
  EXPECT_NEAR(g[1], 0.75f, 1e-6f);  // sin^2(45 deg) = 1/2
  EXPECT_NEAR(g[2], 1.0f, 1e-6f);   // sin^2(90 deg) = 1
  EXPECT_NEAR(g[4], 0.5f, 1e-6f);   // sin^2(180 deg) = 0
  // t = 0: F = 0.3 m, P = 0. x = 0.075 m is a quarter period (sin = 1), y = 0.225 m three
  // quarters (sin = -1): 0.5 * 1 * -1 + 0.5 = 0.
  ASSERT_TRUE(grid_cells(0.075, 0.225, g));
  EXPECT_NEAR(g[0], 0.0f, 1e-6f);
  // t = 12: F = 0.3 + 12 * 0.7 / 24 = 0.65 m, P = 3 pi. x = y = 0.1625 m (a quarter period):
  // sin(3 pi + pi/2) = -1 both, so 0.5 * 1 + 0.5 = 1.
  ASSERT_TRUE(grid_cells(0.1625, 0.1625, g));
  EXPECT_NEAR(g[12], 1.0f, 1e-5f);
  std::array<float, 23> small{};
  EXPECT_FALSE(grid_cells(0.0, 0.0, small));
}

TEST(Labels, DispatchesByKindAndChecksSizes) {
  auto r = open_scan(24);
  r[0] = 1.0f;
  std::array<float, 24> out{};
  out.fill(-1.0f);
  ASSERT_TRUE(compute_labels(LabelConfig{}, view(r), 0.0, 0.0, 0.0, out));
  EXPECT_FLOAT_EQ(out[0], 1.0f);
  EXPECT_FLOAT_EQ(out[8], -1.0f);  // beyond the 8 cells: untouched
  LabelConfig hd{CellKind::kHd12, 4.0f, RangeSampling::kRay};
  ASSERT_TRUE(compute_labels(hd, view(r), 0.0, 0.0, kPi / 2.0, out));
  EXPECT_NEAR(out[3], 1.0f, 1e-6f);
  LabelConfig grid{CellKind::kG24, 4.0f, RangeSampling::kRay};
  ASSERT_TRUE(compute_labels(grid, view(r), 0.0, 0.0, 0.0, out));
  EXPECT_NEAR(out[2], 1.0f, 1e-6f);
  std::array<float, 12> twelve{};
  EXPECT_FALSE(compute_labels(grid, view(r), 0.0, 0.0, 0.0, twelve));
  EXPECT_TRUE(compute_labels(hd, view(r), 0.0, 0.0, 0.0, twelve));
  const std::vector<float> none;
  EXPECT_FALSE(compute_labels(hd, ScanView{none, 0.0f, 0.1f, 10.0f}, 0.0, 0.0, 0.0, out));
  LabelConfig bad{static_cast<CellKind>(9), 4.0f, RangeSampling::kRay};
  EXPECT_FALSE(compute_labels(bad, view(r), 0.0, 0.0, 0.0, out));
}

TEST(ScanView, OfHalScanClampsCount) {
  hal::ScanData s;
  s.count = 5000;
  s.angle_increment_rad = 0.1f;
  s.range_max_m = 8.0f;
  const ScanView v = view_of(s);
  EXPECT_EQ(v.ranges.size(), hal::kMaxRays);
  EXPECT_FLOAT_EQ(v.range_max_m, 8.0f);
  s.count = 24;
  EXPECT_EQ(view_of(s).ranges.size(), 24u);
}

}  // namespace
}  // namespace bcnav::fw::cells
