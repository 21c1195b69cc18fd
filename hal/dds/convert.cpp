#include "hal/dds/convert.hpp"

#include <algorithm>
#include <cstring>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>

namespace bcnav::hal::dds {

namespace {

// The HAL's buffers (hal/types.hpp) are sized by the wire's bounds, without including the wire:
// here, where the two meet, the compiler holds them to it - the IDL's constants and the
// generated members that the conversions below copy into and out of.
template <class Member>
constexpr std::size_t extent_of = std::tuple_size_v<std::remove_cvref_t<Member>>;

static_assert(kMaxRays == msg::LASER_SCAN_MAX_RAYS);
static_assert(kMaxRays == extent_of<decltype(std::declval<msg::LaserScan&>().ranges_m())>);
static_assert(kMaxImageBytes == msg::CAMERA_MAX_BYTES);
static_assert(kMaxImageBytes == extent_of<decltype(std::declval<msg::CameraFrame&>().data())>);
static_assert(kMaxCells == msg::MAX_CELLS);
static_assert(kMaxCells == extent_of<decltype(std::declval<msg::Activations&>().predicted())>);
static_assert(kMaxCells == extent_of<decltype(std::declval<msg::Activations&>().target())>);
static_assert(kMaxStages ==
              extent_of<decltype(std::declval<msg::ControllerStatus&>().stage_calls())>);

// Through a NUL-terminated copy and fixed_string's C-string assignment: its assign(ptr, n) (Fast
// DDS 2.9) sets the length but writes no terminator, and the serializer sends c_str(), so a
// shorter text (an empty failsafe reason) went out with the tail of the previous one.
template <std::size_t N, class FixedString>
void copy_cstr(const std::array<char, N>& in, FixedString& out) {
  std::array<char, N + 1> terminated{};
  std::memcpy(terminated.data(), in.data(), N);
  out = terminated.data();
}

PixelEncoding encoding(std::uint8_t e) {
  switch (e) {
    case msg::ENCODING_RGB8:
      return PixelEncoding::kRgb8;
    case msg::ENCODING_MONO8:
      return PixelEncoding::kMono8;
    default:
      return PixelEncoding::kUnknown;
  }
}

}  // namespace

void to_hal(const msg::LaserScan& in, ScanData& out) {
  out.stamp_ns = in.header().stamp_ns();
  out.seq = in.header().seq();
  out.angle_min_rad = in.angle_min_rad();
  out.angle_increment_rad = in.angle_increment_rad();
  out.range_min_m = in.range_min_m();
  out.range_max_m = in.range_max_m();
  out.count = in.count();  // passed on as is: the controller checks it against the buffer
  const std::size_t n = std::min<std::size_t>(in.count(), kMaxRays);
  std::copy_n(in.ranges_m().begin(), n, out.ranges_m.begin());
}

void to_hal(const msg::Pose2D& in, PoseData& out) {
  out.stamp_ns = in.header().stamp_ns();
  out.seq = in.header().seq();
  out.x_m = in.x_m();
  out.y_m = in.y_m();
  out.yaw_rad = in.yaw_rad();
  out.forward_mps = in.forward_mps();
  out.yaw_rate_rps = in.yaw_rate_rps();
}

void to_hal(const msg::CameraFrame& in, ImageData& out) {
  out.stamp_ns = in.header().stamp_ns();
  out.seq = in.header().seq();
  out.hfov_rad = in.hfov_rad();
  out.width = in.width();
  out.height = in.height();
  out.step_bytes = in.step_bytes();
  out.encoding = encoding(in.encoding());
  const std::size_t bytes = std::min<std::size_t>(
      static_cast<std::size_t>(in.height()) * in.step_bytes(), kMaxImageBytes);
  std::memcpy(out.data.data(), in.data().data(), bytes);
}

void to_wire(const DriveCommand& in, std::uint64_t answers_tick, std::uint32_t session,
             msg::DriveCommand& out) {
  out.header().stamp_ns(in.stamp_ns);
  out.answers_tick(answers_tick);
  out.linear_mps(in.linear_mps);
  out.angular_rps(in.angular_rps);
  out.session(session);
  out.flags(in.stop ? msg::DRIVE_FLAG_STOP : 0);
  out.reserved({0, 0, 0});
}

void to_wire(const ActivationsData& in, msg::Activations& out) {
  out.header().stamp_ns(in.stamp_ns);
  std::copy(in.predicted.begin(), in.predicted.end(), out.predicted().begin());
  std::copy(in.target.begin(), in.target.end(), out.target().begin());
  out.loss(in.loss);
  out.cells(in.cells);
  out.count(static_cast<std::uint8_t>(std::min<std::size_t>(in.count, kMaxCells)));
  out.reserved({0, 0});
}

void to_wire(const StatusData& in, msg::ControllerStatus& out) {
  out.header().stamp_ns(in.stamp_ns);
  copy_cstr(in.mode, out.mode());
  out.failsafe_active(in.failsafe_active);
  copy_cstr(in.failsafe_reason, out.failsafe_reason());
  out.ticks(in.ticks);
  out.overruns(in.overruns);
  out.skipped_cycles(in.skipped_cycles);
  out.jitter_mean_us(in.jitter_mean_us);
  out.jitter_max_us(in.jitter_max_us);
  const std::size_t n = std::min<std::size_t>(in.stage_count, kMaxStages);
  out.stage_count(static_cast<std::uint8_t>(n));
  std::string names;
  for (std::size_t i = 0; i < kMaxStages; ++i) {
    const StageSummary& s = in.stages[i];
    const bool used = i < n;
    if (used) {
      if (!names.empty()) names += ',';
      names += std::string_view(s.name.data(), ::strnlen(s.name.data(), s.name.size()));
    }
    out.stage_calls()[i] = used ? s.count : 0;
    out.stage_mean_us()[i] = used ? s.mean_us : 0.0;
    out.stage_stddev_us()[i] = used ? s.stddev_us : 0.0;
    out.stage_max_us()[i] = used ? s.max_us : 0.0;
  }
  out.stage_names(names.substr(0, 128));
  out.train_loss(in.train_loss);
  out.train_steps(in.train_steps);
  out.interventions(in.interventions);
  out.contacts(in.contacts);
}

void ContactTracker::add(const msg::Contact& c) {
  ++data_.seq;
  data_.stamp_ns = c.header().stamp_ns();
  data_.contacts_total = c.contacts_total();
  data_.normal_x = c.normal_x();
  data_.normal_y = c.normal_y();
  const auto begin = touching_.begin();
  const auto end = begin + static_cast<std::ptrdiff_t>(touching_count_);
  const auto it = std::find(begin, end, c.surface_id());
  if (c.phase() == msg::CONTACT_END) {
    if (it != end) {
      *it = touching_[touching_count_ - 1];
      --touching_count_;
    }
    overflow_ = false;
  } else if (it == end) {  // BEGIN, or ONGOING of a contact whose BEGIN we missed
    if (touching_count_ < kMaxTouching) {
      touching_[touching_count_++] = c.surface_id();
    } else {
      overflow_ = true;
    }
  }
  data_.touching = touching_count_ > 0 || overflow_;
}

}  // namespace bcnav::hal::dds
