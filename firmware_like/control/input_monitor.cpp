#include "firmware_like/control/input_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <string_view>

#include "firmware_like/control/fixed_text.hpp"

namespace bcnav::fw::control {

namespace {

constexpr std::array<const char*, kInputCount> kInputNames = {"scanner", "camera", "pose", "link"};
constexpr std::array<const char*, kFaultCount> kFaultNames = {
    "ok",
    "never received",
    "stale",
    "NaN range",
    "Inf range",
    "negative range",
    "absurd range",
    "bad ray count",
    "bad scan geometry",
    "wrong image size",
    "wrong encoding",
    "wrong step",
    "non-finite pose",
    "robot lost",
    "never connected",
};

// Faults that judge one sample, as opposed to the input's state over time.
bool is_sample_fault(Fault f) {
  return f != Fault::kNone && f != Fault::kNeverReceived && f != Fault::kStale &&
         f != Fault::kLinkLost && f != Fault::kNeverConnected;
}

const char* encoding_name(hal::PixelEncoding e) {
  switch (e) {
    case hal::PixelEncoding::kRgb8:
      return "rgb8";
    case hal::PixelEncoding::kMono8:
      return "mono8";
    case hal::PixelEncoding::kUnknown:
      break;
  }
  return "unknown";
}

std::int64_t periods_to_ns(double periods, std::int64_t period_ns) {
  return static_cast<std::int64_t>(std::llround(periods * static_cast<double>(period_ns)));
}

}  // namespace

const char* input_name(Input input) {
  const auto i = static_cast<std::size_t>(input);
  return i < kInputCount ? kInputNames[i] : "?";
}

const char* fault_name(Fault fault) {
  const auto i = static_cast<std::size_t>(fault);
  return i < kFaultCount ? kFaultNames[i] : "?";
}

InputMonitor::InputMonitor(const MonitorConfig& config) : config_(config) {
  state(Input::kScanner).required = config.require_scanner;
  state(Input::kCamera).required = config.require_camera;
  state(Input::kPose).required = config.require_pose;
  state(Input::kLink).required = config.require_link;
  state(Input::kScanner).stale_limit_ns =
      periods_to_ns(config.scanner_stale_periods, config.period_ns);
  state(Input::kCamera).stale_limit_ns =
      periods_to_ns(config.camera_stale_periods, config.period_ns);
  state(Input::kPose).stale_limit_ns = periods_to_ns(config.pose_stale_periods, config.period_ns);
  // A required input is missing until it shows up: the robot starts stopped.
  for (const Input in : {Input::kScanner, Input::kCamera, Input::kPose}) {
    if (state(in).required) {
      raise(in, Fault::kNeverReceived, false);
      FixedText(state(in).text).str(input_name(in)).str(": never received");
    }
  }
  if (state(Input::kLink).required) {
    raise(Input::kLink, Fault::kNeverConnected, false);
    FixedText(state(Input::kLink).text).str("link: never connected");
  }
  update_reason();
}

void InputMonitor::raise(Input input, Fault fault, bool sample_fault) {
  State& st = state(input);
  if (sample_fault || st.fault != fault) {
    ++counts_[static_cast<std::size_t>(input)][static_cast<std::size_t>(fault)];
  }
  st.fault = fault;
}

void InputMonitor::clear(Input input) {
  State& st = state(input);
  st.fault = Fault::kNone;
  st.text[0] = '\0';
}

void InputMonitor::judge_age(Input input, std::int64_t now_ns) {
  State& st = state(input);
  if (is_sample_fault(st.fault)) return;  // the bad sample stays the reason until a good one
  if (!st.received) {
    raise(input, Fault::kNeverReceived, false);
    FixedText(st.text).str(input_name(input)).str(": never received");
    return;
  }
  const std::int64_t age = now_ns - st.newest_stamp_ns;
  if (age > st.stale_limit_ns) {
    raise(input, Fault::kStale, false);
    FixedText(st.text)
        .str(input_name(input))
        .str(": stale, newest sample ")
        .fixed(static_cast<double>(age) * 1e-9, 3)
        .str(" s old (limit ")
        .fixed(static_cast<double>(st.stale_limit_ns) * 1e-9, 3)
        .str(" s)");
  } else {
    clear(input);
  }
}

void InputMonitor::conclude(Input input, bool fresh, Fault bad, std::int64_t stamp_ns,
                            std::int64_t now_ns) {
  State& st = state(input);
  if (fresh) {
    if (bad != Fault::kNone) {
      raise(input, bad, true);
      update_reason();
      return;
    }
    if (is_sample_fault(st.fault)) st.fault = Fault::kNone;  // stale stays one episode
    st.received = true;
    st.newest_stamp_ns = stamp_ns;
  }
  judge_age(input, now_ns);
  update_reason();
}

void InputMonitor::check_scan(const hal::ScanData& s, bool fresh, std::int64_t now_ns) {
  constexpr Input kIn = Input::kScanner;
  State& st = state(kIn);
  Fault bad = Fault::kNone;
  if (fresh) {
    FixedText t(st.text);
    t.str("scanner: ");
    if (s.count == 0) {
      bad = Fault::kBadRayCount;
      t.str("no rays");
    } else if (s.count > hal::kMaxRays) {
      bad = Fault::kBadRayCount;
      t.num(std::uint64_t{s.count}).str(" rays, more than the ").num(std::uint64_t{hal::kMaxRays});
    } else if (config_.expected_rays != 0 && s.count != config_.expected_rays) {
      bad = Fault::kBadRayCount;
      t.num(std::uint64_t{s.count})
          .str(" rays, expected ")
          .num(std::uint64_t{config_.expected_rays});
    } else if (!std::isfinite(s.angle_increment_rad) || s.angle_increment_rad == 0.0f) {
      bad = Fault::kBadGeometry;
      t.str("bad geometry, angle increment ").fixed(s.angle_increment_rad, 6).str(" rad");
    } else if (!std::isfinite(s.angle_min_rad)) {
      bad = Fault::kBadGeometry;
      t.str("bad geometry, angle min ").fixed(s.angle_min_rad, 6).str(" rad");
    } else {
      double limit = config_.absurd_range_m;
      const double range_max = s.range_max_m;
      if (std::isfinite(range_max) && range_max > 0.0) {
        limit = std::min(limit, range_max * config_.absurd_range_factor);
      }
      for (std::uint32_t i = 0; i < s.count; ++i) {
        const float r = s.ranges_m[i];
        if (std::isnan(r)) {
          bad = Fault::kNanRange;
        } else if (std::isinf(r)) {
          bad = Fault::kInfRange;
        } else if (r < 0.0f) {
          bad = Fault::kNegativeRange;
        } else if (r > limit) {
          bad = Fault::kAbsurdRange;
        } else {
          continue;
        }
        t.str("ray ").num(std::uint64_t{i}).str(" is ");
        if (bad == Fault::kNanRange) {
          t.str("NaN");
        } else if (bad == Fault::kInfRange) {
          t.str(r > 0.0f ? "+Inf" : "-Inf");
        } else if (bad == Fault::kNegativeRange) {
          t.str("negative (").fixed(r, 3).str(" m)");
        } else {
          t.fixed(r, 3).str(" m (limit ").fixed(limit, 3).str(" m)");
        }
        break;
      }
    }
  }
  conclude(kIn, fresh, bad, s.stamp_ns, now_ns);
}

void InputMonitor::check_image(const hal::ImageData& s, bool fresh, std::int64_t now_ns) {
  constexpr Input kIn = Input::kCamera;
  State& st = state(kIn);
  Fault bad = Fault::kNone;
  if (fresh) {
    FixedText t(st.text);
    t.str("camera: ");
    const std::uint64_t min_step = std::uint64_t{s.width} * 3;
    if (s.width != config_.image_width || s.height != config_.image_height) {
      bad = Fault::kWrongImageSize;
      t.str("frame ")
          .num(std::uint64_t{s.width})
          .ch('x')
          .num(std::uint64_t{s.height})
          .str(", expected ")
          .num(std::uint64_t{config_.image_width})
          .ch('x')
          .num(std::uint64_t{config_.image_height});
    } else if (s.encoding != hal::PixelEncoding::kRgb8) {
      bad = Fault::kWrongEncoding;
      t.str("encoding ").str(encoding_name(s.encoding)).str(", expected rgb8");
    } else if (s.step_bytes < min_step) {
      bad = Fault::kWrongStep;
      t.str("step ")
          .num(std::uint64_t{s.step_bytes})
          .str(" bytes, less than width x 3 = ")
          .num(min_step);
    } else if (std::uint64_t{s.step_bytes} * s.height > hal::kMaxImageBytes) {
      bad = Fault::kWrongStep;
      t.str("step ")
          .num(std::uint64_t{s.step_bytes})
          .str(" bytes x ")
          .num(std::uint64_t{s.height})
          .str(" rows exceeds the ")
          .num(std::uint64_t{hal::kMaxImageBytes})
          .str("-byte frame");
    }
  }
  conclude(kIn, fresh, bad, s.stamp_ns, now_ns);
}

void InputMonitor::check_pose(const hal::PoseData& s, bool fresh, std::int64_t now_ns) {
  constexpr Input kIn = Input::kPose;
  State& st = state(kIn);
  Fault bad = Fault::kNone;
  if (fresh) {
    const std::array<std::pair<const char*, double>, 5> fields = {{{"x", s.x_m},
                                                                   {"y", s.y_m},
                                                                   {"yaw", s.yaw_rad},
                                                                   {"forward speed", s.forward_mps},
                                                                   {"yaw rate", s.yaw_rate_rps}}};
    for (const auto& [name, v] : fields) {
      if (std::isfinite(v)) continue;
      FixedText(st.text).str("pose: ").str(name).str(std::isnan(v) ? " is NaN" : " is Inf");
      bad = Fault::kNonFinitePose;
      break;
    }
  }
  conclude(kIn, fresh, bad, s.stamp_ns, now_ns);
}

void InputMonitor::check_link(hal::LinkState link) {
  constexpr Input kIn = Input::kLink;
  State& st = state(kIn);
  switch (link) {
    case hal::LinkState::kConnected:
      clear(kIn);
      break;
    case hal::LinkState::kLost:
      raise(kIn, Fault::kLinkLost, false);
      FixedText(st.text).str("link: robot lost");
      break;
    case hal::LinkState::kWaiting:
      raise(kIn, Fault::kNeverConnected, false);
      FixedText(st.text).str("link: never connected");
      break;
  }
  update_reason();
}

bool InputMonitor::ok() const {
  return active_faults() == 0;
}

std::size_t InputMonitor::active_faults() const {
  std::size_t n = 0;
  for (const State& st : states_) n += (st.required && st.fault != Fault::kNone) ? 1 : 0;
  return n;
}

void InputMonitor::update_reason() {
  FixedText t(reason_);
  const std::size_t active = active_faults();
  for (const Input in : {Input::kLink, Input::kScanner, Input::kPose, Input::kCamera}) {
    const State& st = state(in);
    if (!st.required || st.fault == Fault::kNone) continue;
    t.str(st.text.data());
    if (active > 1) t.str(" (+").num(std::uint64_t{active - 1}).str(" more)");
    return;
  }
}

std::size_t InputMonitor::format_counts(std::span<char> out) const {
  FixedText t(out);
  for_each_count([&](Input in, Fault f, std::uint64_t n) {
    t.str(input_name(in)).ch(' ').str(fault_name(f)).str(": ").num(n).ch('\n');
  });
  return t.size();
}

}  // namespace bcnav::fw::control
