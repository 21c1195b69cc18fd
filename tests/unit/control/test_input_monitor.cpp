#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <string>
#include <type_traits>

#include "firmware_like/control/input_monitor.hpp"

namespace bcnav::fw::control {
namespace {

constexpr std::int64_t kPeriod = 25'000'000;  // the default: 40 Hz
constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

hal::ScanData good_scan(std::int64_t stamp) {
  hal::ScanData s;
  s.stamp_ns = stamp;
  s.angle_min_rad = -3.14159f;
  s.angle_increment_rad = 2.0f * 3.14159f / 360.0f;
  s.range_min_m = 0.1f;
  s.range_max_m = 30.0f;
  s.count = 360;
  for (std::uint32_t i = 0; i < s.count; ++i) s.ranges_m[i] = 2.0f;
  return s;
}

hal::ImageData good_image(std::int64_t stamp) {
  hal::ImageData im;
  im.stamp_ns = stamp;
  im.width = 256;
  im.height = 256;
  im.step_bytes = 256 * 3;
  im.encoding = hal::PixelEncoding::kRgb8;
  return im;
}

hal::PoseData good_pose(std::int64_t stamp) {
  hal::PoseData p;
  p.stamp_ns = stamp;
  p.x_m = 1.0;
  p.y_m = 2.0;
  return p;
}

// The images are large: keep them out of the stack of every test.
hal::ImageData& image_buffer() {
  static hal::ImageData im;
  return im;
}

// One tick with every input fresh and valid at time t.
void all_good(InputMonitor& m, std::int64_t t) {
  m.check_link(hal::LinkState::kConnected);
  m.check_scan(good_scan(t), true, t);
  image_buffer() = good_image(t);
  m.check_image(image_buffer(), true, t);
  m.check_pose(good_pose(t), true, t);
}

bool contains(const char* text, const char* part) {
  return std::string_view(text).find(part) != std::string_view::npos;
}

TEST(InputMonitor, StartsStoppedUntilEveryRequiredInputArrives) {
  InputMonitor m{MonitorConfig{}};
  EXPECT_FALSE(m.ok());
  EXPECT_EQ(m.active_faults(), 4u);
  EXPECT_STREQ(m.reason(), "link: never connected (+3 more)");
  EXPECT_EQ(m.fault(Input::kScanner), Fault::kNeverReceived);
  EXPECT_EQ(m.count(Input::kScanner, Fault::kNeverReceived), 1u);
  EXPECT_EQ(m.count(Input::kLink, Fault::kNeverConnected), 1u);

  m.check_link(hal::LinkState::kConnected);
  m.check_scan(good_scan(0), true, 0);
  m.check_pose(good_pose(0), true, 0);
  image_buffer() = good_image(0);
  m.check_image(image_buffer(), false, 0);  // the camera has not sent anything yet
  EXPECT_FALSE(m.ok());
  EXPECT_STREQ(m.reason(), "camera: never received");
  EXPECT_EQ(m.count(Input::kCamera, Fault::kNeverReceived), 1u);  // one episode, not per tick

  all_good(m, kPeriod);
  EXPECT_TRUE(m.ok());
  EXPECT_STREQ(m.reason(), "");
}

TEST(InputMonitor, LaserOnlyConfigurationDoesNotNeedTheCamera) {
  MonitorConfig c;
  c.require_camera = false;
  InputMonitor m{c};
  m.check_link(hal::LinkState::kConnected);
  m.check_scan(good_scan(0), true, 0);
  m.check_pose(good_pose(0), true, 0);
  EXPECT_TRUE(m.ok());
  image_buffer() = good_image(0);
  image_buffer().width = 64;
  m.check_image(image_buffer(), true, 0);  // judged and counted, but does not stop the robot
  EXPECT_TRUE(m.ok());
  EXPECT_EQ(m.fault(Input::kCamera), Fault::kWrongImageSize);
  EXPECT_EQ(m.count(Input::kCamera, Fault::kWrongImageSize), 1u);
}

struct ScanCase {
  const char* label;
  void (*spoil)(hal::ScanData&);
  Fault fault;
  const char* reason;
};

const ScanCase kScanCases[] = {
    {"nan", [](hal::ScanData& s) { s.ranges_m[5] = kNan; }, Fault::kNanRange,
     "scanner: ray 5 is NaN"},
    {"inf", [](hal::ScanData& s) { s.ranges_m[7] = kInf; }, Fault::kInfRange,
     "scanner: ray 7 is +Inf"},
    {"neg", [](hal::ScanData& s) { s.ranges_m[9] = -0.25f; }, Fault::kNegativeRange,
     "scanner: ray 9 is negative (-0.250 m)"},
    {"absurd_factor", [](hal::ScanData& s) { s.ranges_m[11] = 46.0f; }, Fault::kAbsurdRange,
     "scanner: ray 11 is 46.000 m (limit 45.000 m)"},
    {"absurd_abs",
     [](hal::ScanData& s) {
       s.range_max_m = 0.0f;  // no usable range_max: the absolute limit alone
       s.ranges_m[0] = 1500.0f;
     },
     Fault::kAbsurdRange, "scanner: ray 0 is 1500.000 m (limit 1000.000 m)"},
    {"zero_rays", [](hal::ScanData& s) { s.count = 0; }, Fault::kBadRayCount, "scanner: no rays"},
    {"too_many", [](hal::ScanData& s) { s.count = 2000; }, Fault::kBadRayCount,
     "scanner: 2000 rays, more than the 1440"},
    {"zero_increment", [](hal::ScanData& s) { s.angle_increment_rad = 0.0f; }, Fault::kBadGeometry,
     "scanner: bad geometry, angle increment 0.000000 rad"},
    {"nan_increment", [](hal::ScanData& s) { s.angle_increment_rad = kNan; }, Fault::kBadGeometry,
     "scanner: bad geometry, angle increment nan rad"},
};

TEST(InputMonitor, EveryScanFaultIsDetectedCountedAndNamedThenClears) {
  for (const ScanCase& c : kScanCases) {
    SCOPED_TRACE(c.label);
    InputMonitor m{MonitorConfig{}};
    all_good(m, 0);
    ASSERT_TRUE(m.ok());
    hal::ScanData s = good_scan(kPeriod);
    c.spoil(s);
    m.check_scan(s, true, kPeriod);
    EXPECT_FALSE(m.ok());
    EXPECT_EQ(m.fault(Input::kScanner), c.fault);
    EXPECT_EQ(m.count(Input::kScanner, c.fault), 1u);
    EXPECT_STREQ(m.reason(), c.reason);
    // No new sample: the bad one stays the reason (and is not counted again).
    m.check_scan(s, false, kPeriod + 1);
    EXPECT_STREQ(m.reason(), c.reason);
    EXPECT_EQ(m.count(Input::kScanner, c.fault), 1u);
    // Another bad sample counts again.
    m.check_scan(s, true, kPeriod + 2);
    EXPECT_EQ(m.count(Input::kScanner, c.fault), 2u);
    // The next fresh valid sample clears it.
    m.check_scan(good_scan(2 * kPeriod), true, 2 * kPeriod);
    EXPECT_TRUE(m.ok()) << m.reason();
  }
}

TEST(InputMonitor, ExpectedRayCount) {
  MonitorConfig c;
  c.expected_rays = 720;
  InputMonitor m{c};
  all_good(m, 0);  // 360 rays
  EXPECT_EQ(m.fault(Input::kScanner), Fault::kBadRayCount);
  EXPECT_STREQ(m.reason(), "scanner: 360 rays, expected 720");
}

TEST(InputMonitor, ImageFaults) {
  struct Case {
    void (*spoil)(hal::ImageData&);
    Fault fault;
    const char* reason;
  };
  const Case cases[] = {
      {[](hal::ImageData& im) { im.width = im.height = 128; }, Fault::kWrongImageSize,
       "camera: frame 128x128, expected 256x256"},
      {[](hal::ImageData& im) { im.encoding = hal::PixelEncoding::kMono8; }, Fault::kWrongEncoding,
       "camera: encoding mono8, expected rgb8"},
      {[](hal::ImageData& im) { im.step_bytes = 256; }, Fault::kWrongStep,
       "camera: step 256 bytes, less than width x 3 = 768"},
      {[](hal::ImageData& im) { im.step_bytes = 1024; }, Fault::kWrongStep,
       "camera: step 1024 bytes x 256 rows exceeds the 196608-byte frame"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.reason);
    InputMonitor m{MonitorConfig{}};
    all_good(m, 0);
    image_buffer() = good_image(kPeriod);
    c.spoil(image_buffer());
    m.check_image(image_buffer(), true, kPeriod);
    EXPECT_FALSE(m.ok());
    EXPECT_EQ(m.fault(Input::kCamera), c.fault);
    EXPECT_EQ(m.count(Input::kCamera, c.fault), 1u);
    EXPECT_STREQ(m.reason(), c.reason);
    image_buffer() = good_image(2 * kPeriod);
    m.check_image(image_buffer(), true, 2 * kPeriod);
    EXPECT_TRUE(m.ok());
  }
}

TEST(InputMonitor, PaddedRowsThatFitTheBufferPass) {
  // A camera may end each row with padding (the controller packs the rows before any network
  // reads them, control/packed_rows.hpp); only rows short of the pixels or past the buffer fail.
  MonitorConfig config;
  config.image_width = config.image_height = 128;
  InputMonitor m{config};
  all_good(m, 0);
  for (const std::uint16_t step : {std::uint16_t{384}, std::uint16_t{400}, std::uint16_t{1536}}) {
    SCOPED_TRACE(step);
    image_buffer() = good_image(kPeriod);
    image_buffer().width = image_buffer().height = 128;
    image_buffer().step_bytes = step;
    m.check_image(image_buffer(), true, kPeriod);
    EXPECT_EQ(m.fault(Input::kCamera), Fault::kNone) << m.reason(Input::kCamera);
  }
  image_buffer().step_bytes = 1537;
  m.check_image(image_buffer(), true, kPeriod);
  EXPECT_EQ(m.fault(Input::kCamera), Fault::kWrongStep);
}

TEST(InputMonitor, NonFinitePose) {
  InputMonitor m{MonitorConfig{}};
  all_good(m, 0);
  hal::PoseData p = good_pose(kPeriod);
  p.yaw_rad = std::nan("");
  m.check_pose(p, true, kPeriod);
  EXPECT_EQ(m.fault(Input::kPose), Fault::kNonFinitePose);
  EXPECT_STREQ(m.reason(), "pose: yaw is NaN");
  p = good_pose(kPeriod);
  p.x_m = -HUGE_VAL;
  m.check_pose(p, true, kPeriod);
  EXPECT_STREQ(m.reason(), "pose: x is Inf");
  EXPECT_EQ(m.count(Input::kPose, Fault::kNonFinitePose), 2u);
  m.check_pose(good_pose(2 * kPeriod), true, 2 * kPeriod);
  EXPECT_TRUE(m.ok());
}

TEST(InputMonitor, LinkLostComesFirstAndRecovers) {
  InputMonitor m{MonitorConfig{}};
  all_good(m, 0);
  m.check_link(hal::LinkState::kLost);
  EXPECT_FALSE(m.ok());
  EXPECT_STREQ(m.reason(), "link: robot lost");
  EXPECT_EQ(m.fault(Input::kLink), Fault::kLinkLost);
  // With the link gone the scanner goes stale as well; the link stays the reason shown.
  m.check_scan(good_scan(0), false, 10 * kPeriod);
  EXPECT_EQ(m.fault(Input::kScanner), Fault::kStale);
  EXPECT_STREQ(m.reason(), "link: robot lost (+1 more)");
  m.check_link(hal::LinkState::kLost);
  EXPECT_EQ(m.count(Input::kLink, Fault::kLinkLost), 1u);  // one episode
  all_good(m, 11 * kPeriod);
  EXPECT_TRUE(m.ok());
}

// The scanner publishes every tick, stamped with the tick's time, up to tick 10 and then stops.
// Tick 11 is its first missed sample. The limit is 2 periods (50 ms) and a fault needs the age
// to exceed it: tick 12 (age 50 ms) still passes, tick 13 (75 ms) trips - the third tick after
// the last sample, within 3 ticks of the first missed one.
TEST(InputMonitor, StoppedScannerTripsOnItsThirdMissedTick) {
  InputMonitor m{MonitorConfig{}};
  const hal::ScanData last = good_scan(10 * kPeriod);
  int tripped_at = -1;
  for (int k = 0; k <= 20 && tripped_at < 0; ++k) {
    const std::int64_t now = k * kPeriod;
    m.check_link(hal::LinkState::kConnected);
    m.check_pose(good_pose(now), true, now);
    image_buffer() = good_image(now - now % (2 * kPeriod));
    m.check_image(image_buffer(), k % 2 == 0, now);
    if (k <= 10) {
      m.check_scan(good_scan(now), true, now);
    } else {
      m.check_scan(last, false, now);
    }
    if (k > 0 && !m.ok()) tripped_at = k;
  }
  EXPECT_EQ(tripped_at, 13);
  EXPECT_EQ(m.fault(Input::kScanner), Fault::kStale);
  EXPECT_STREQ(m.reason(), "scanner: stale, newest sample 0.075 s old (limit 0.050 s)");
  EXPECT_EQ(m.count(Input::kScanner, Fault::kStale), 1u);
}

// The camera sends every 2nd tick (20 Hz at 40 Hz); the last frame is at tick 10, the one due
// at tick 12 never comes. Limit 4 periods: tick 14 (age 100 ms) passes, tick 15 (125 ms) trips.
TEST(InputMonitor, StoppedCameraTripsThreeTicksAfterItsMissedFrame) {
  InputMonitor m{MonitorConfig{}};
  int tripped_at = -1;
  for (int k = 0; k <= 20 && tripped_at < 0; ++k) {
    const std::int64_t now = k * kPeriod;
    m.check_link(hal::LinkState::kConnected);
    m.check_scan(good_scan(now), true, now);
    m.check_pose(good_pose(now), true, now);
    const bool fresh = k % 2 == 0 && k <= 10;
    if (fresh) image_buffer() = good_image(now);
    m.check_image(image_buffer(), fresh, now);
    if (k > 0 && !m.ok()) tripped_at = k;
  }
  EXPECT_EQ(tripped_at, 15);
  EXPECT_STREQ(m.reason(), "camera: stale, newest sample 0.125 s old (limit 0.100 s)");
}

TEST(InputMonitor, StaleTripsExactlyWhenTheAgePassesTheLimitAndRecovers) {
  InputMonitor m{MonitorConfig{}};
  all_good(m, 0);
  const hal::ScanData s = good_scan(0);
  m.check_scan(s, false, 2 * kPeriod);  // age == limit: still fine
  EXPECT_TRUE(m.ok());
  m.check_scan(s, false, 2 * kPeriod + 1);  // 1 ns more: stale
  EXPECT_EQ(m.fault(Input::kScanner), Fault::kStale);
  EXPECT_EQ(m.count(Input::kScanner, Fault::kStale), 1u);
  m.check_scan(s, false, 3 * kPeriod);
  EXPECT_EQ(m.count(Input::kScanner, Fault::kStale), 1u);  // still the same episode
  EXPECT_TRUE(contains(m.reason(), "0.075 s old"));

  // A fresh sample that is itself too old does not end it.
  m.check_scan(good_scan(0), true, 3 * kPeriod);
  EXPECT_EQ(m.fault(Input::kScanner), Fault::kStale);
  EXPECT_EQ(m.count(Input::kScanner, Fault::kStale), 1u);
  // A fresh valid one does, on that very tick.
  m.check_scan(good_scan(3 * kPeriod), true, 3 * kPeriod);
  m.check_pose(good_pose(3 * kPeriod), true, 3 * kPeriod);
  image_buffer() = good_image(3 * kPeriod);
  m.check_image(image_buffer(), true, 3 * kPeriod);
  EXPECT_TRUE(m.ok()) << m.reason();
  // A second episode counts again.
  m.check_scan(s, false, 6 * kPeriod);
  EXPECT_EQ(m.count(Input::kScanner, Fault::kStale), 2u);
}

TEST(InputMonitor, ConfigurableStaleLimit) {
  MonitorConfig c;
  c.period_ns = 10'000'000;
  c.scanner_stale_periods = 15.0;  // 150 ms
  InputMonitor m{c};
  all_good(m, 0);
  m.check_scan(good_scan(0), false, 150'000'000);
  EXPECT_EQ(m.fault(Input::kScanner), Fault::kNone);
  m.check_scan(good_scan(0), false, 250'000'000);
  EXPECT_STREQ(m.reason(Input::kScanner),
               "scanner: stale, newest sample 0.250 s old (limit 0.150 s)");
}

TEST(InputMonitor, NamesAndCountSummary) {
  std::set<std::string> names;
  for (std::size_t f = 0; f < kFaultCount; ++f) {
    const char* n = fault_name(static_cast<Fault>(f));
    ASSERT_NE(n, nullptr);
    EXPECT_GT(std::string_view(n).size(), 1u);
    names.insert(n);
  }
  EXPECT_EQ(names.size(), kFaultCount);  // all distinct
  EXPECT_STREQ(input_name(Input::kCamera), "camera");

  InputMonitor m{MonitorConfig{}};
  all_good(m, 0);
  hal::ScanData s = good_scan(kPeriod);
  s.ranges_m[3] = kNan;
  m.check_scan(s, true, kPeriod);
  m.check_link(hal::LinkState::kLost);
  std::array<char, 512> out{};
  const std::size_t n = m.format_counts(out);
  const std::string_view text(out.data(), n);
  EXPECT_NE(text.find("scanner never received: 1\n"), std::string_view::npos) << text;
  EXPECT_NE(text.find("scanner NaN range: 1\n"), std::string_view::npos) << text;
  EXPECT_NE(text.find("link robot lost: 1\n"), std::string_view::npos) << text;
  int visited = 0;
  m.for_each_count([&](Input, Fault, std::uint64_t count) {
    EXPECT_GT(count, 0u);
    ++visited;
  });
  EXPECT_EQ(visited, 6);  // 4 never-received/never-connected, the NaN scan, the lost link
}

// The monitor holds its text in fixed buffers: it is a plain value type without heap members.
static_assert(std::is_trivially_copyable_v<MonitorConfig>);
static_assert(std::is_trivially_copyable_v<InputMonitor>);

}  // namespace
}  // namespace bcnav::fw::control
