// The plain data that crosses the HAL: what the controller reads from its sensors and writes to
// its actuators and its telemetry. Fixed-size (no heap), trivially copyable, and free of any
// middleware or simulator type, so a board for real hardware fills the same structs.
//
// Conventions (the same as the wire, docs/topics.md): stamps are nanoseconds of the control
// clock (simulation time in lockstep, CLOCK_MONOTONIC in real time); seq counts the samples of
// one source from 0; angles are counter-clockwise from straight ahead (robot frame) or from +x
// (world frame, +x East, +y North).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace bcnav::hal {

// The wire's bounds (idl/), which this file does not include: hal/dds/convert.cpp checks each
// against the generated types at compile time.
inline constexpr std::size_t kMaxRays = 1440;                 // LASER_SCAN_MAX_RAYS
inline constexpr std::size_t kMaxImageBytes = 256 * 256 * 3;  // CAMERA_MAX_BYTES
inline constexpr std::size_t kMaxCells = 24;                  // MAX_CELLS
inline constexpr std::size_t kMaxStages = 8;                  // ControllerStatus's stage arrays

// A planar 360 degree scan: ray i points at angle_min_rad + i * angle_increment_rad.
struct ScanData {
  std::int64_t stamp_ns = 0;
  std::uint64_t seq = 0;
  float angle_min_rad = 0.0f;
  float angle_increment_rad = 0.0f;
  float range_min_m = 0.0f;
  float range_max_m = 0.0f;
  std::uint32_t count = 0;  // rays used in ranges_m; may be anything, the controller checks
  std::array<float, kMaxRays> ranges_m{};
};

enum class PixelEncoding : std::uint8_t { kUnknown = 0, kRgb8 = 1, kMono8 = 2 };

struct ImageData {
  std::int64_t stamp_ns = 0;
  std::uint64_t seq = 0;
  float hfov_rad = 0.0f;
  std::uint16_t width = 0;
  std::uint16_t height = 0;
  std::uint16_t step_bytes = 0;  // bytes per row
  PixelEncoding encoding = PixelEncoding::kUnknown;
  std::array<std::uint8_t, kMaxImageBytes> data{};  // rows top to bottom
};

struct PoseData {
  std::int64_t stamp_ns = 0;
  std::uint64_t seq = 0;
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
  double forward_mps = 0.0;
  double yaw_rate_rps = 0.0;
};

// The bumper: contacts aggregated since start. A new contact shows as a larger contacts_total.
struct ContactData {
  std::int64_t stamp_ns = 0;         // stamp of the newest contact event
  std::uint64_t seq = 0;             // contact events received
  std::uint32_t contacts_total = 0;  // contacts begun since the robot started
  bool touching = false;             // a contact is ongoing
  double normal_x = 0.0;             // newest contact's unit normal, obstacle -> robot, world frame
  double normal_y = 0.0;
};

struct DriveCommand {
  std::int64_t stamp_ns = 0;
  double linear_mps = 0.0;
  double angular_rps = 0.0;
  bool stop = false;  // failsafe stop: the drive brakes to zero
};

struct ActivationsData {
  std::int64_t stamp_ns = 0;
  std::uint8_t cells = 0;  // CELLS_* on the wire (1 b8, 2 b12, 3 b24, 4 g24, 5 hd12)
  std::uint8_t count = 0;
  std::array<float, kMaxCells> predicted{};
  std::array<float, kMaxCells> target{};
  float loss = 0.0f;
};

struct StageSummary {
  std::array<char, 16> name{};  // NUL-terminated
  std::uint64_t count = 0;
  double mean_us = 0.0;
  double stddev_us = 0.0;
  double max_us = 0.0;
};

struct StatusData {
  std::int64_t stamp_ns = 0;
  std::array<char, 16> mode{};  // NUL-terminated
  bool failsafe_active = false;
  std::array<char, 128> failsafe_reason{};  // NUL-terminated; which input and why
  std::uint64_t ticks = 0;
  std::uint64_t overruns = 0;
  std::uint64_t skipped_cycles = 0;
  double jitter_mean_us = 0.0;
  double jitter_max_us = 0.0;
  std::uint8_t stage_count = 0;
  std::array<StageSummary, kMaxStages> stages{};
  float train_loss = 0.0f;
  std::uint64_t train_steps = 0;
  std::uint32_t interventions = 0;
  std::uint32_t contacts = 0;
};

}  // namespace bcnav::hal
