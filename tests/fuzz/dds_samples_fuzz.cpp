// libFuzzer entry point for what the controller and the simulation receive over DDS: the first
// byte picks a bcnav_msgs type, the rest is the serialized payload (CDR with its encapsulation
// header) as a DataReader hands it to the type's PubSubType::deserialize. A sample that
// deserializes goes where the receiver sends it: the controller's scan, pose and camera through
// hal/dds/convert.cpp's to_hal into the InputMonitor's checks (and an accepted frame into
// pack_rows), contacts into the ContactTracker, drive commands into the simulation's
// CommandTracker, ticks, activations and status as the tools read them. A refused payload
// (deserialize returns false) is fine; a crash, a sanitizer report, an exception escaping
// deserialize (in a DataReader it would end the process) or a broken invariant is a bug.
//
// Built with clang into dds_samples_libfuzzer (tests/fuzz/CMakeLists.txt), with the generated
// types of the build folder, convert.cpp, input_monitor.cpp and command_tracker.cpp compiled
// in and the system's Fast DDS and Fast CDR linked.
#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>

#include "bcnav_msgs/ActivationsPubSubTypes.h"
#include "bcnav_msgs/CameraFramePubSubTypes.h"
#include "bcnav_msgs/ContactPubSubTypes.h"
#include "bcnav_msgs/ControllerStatusPubSubTypes.h"
#include "bcnav_msgs/DriveCommandPubSubTypes.h"
#include "bcnav_msgs/LaserScanPubSubTypes.h"
#include "bcnav_msgs/Pose2DPubSubTypes.h"
#include "bcnav_msgs/SimTickPubSubTypes.h"
#include "firmware_like/control/input_monitor.hpp"
#include "firmware_like/control/packed_rows.hpp"
#include "hal/dds/convert.hpp"
#include "idl/wire/guarded_type.hpp"
#include "sim_backend/node/command_tracker.hpp"

namespace {

using namespace bcnav;
namespace fc = fw::control;

void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "broken invariant: %s\n", what);
    std::abort();
  }
}

// Reads every byte of an object: ASan and UBSan see uninitialised or out-of-bounds state.
template <class T>
void touch(const T& v) {
  const auto* p = reinterpret_cast<const unsigned char*>(&v);
  unsigned sum = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i) sum += p[i];
  asm volatile("" : : "r"(sum));
}

// Deserializes `payload` into `out` as a bcnav DataReader does, through the type support the
// readers register (idl/wire/guarded_type.hpp); false when refused. An exception escaping it
// would end the receiving process: here it ends the fuzzer, a finding. (The first one, a bad
// encapsulation header, is corpus/dds_samples/regression_bad_encapsulation.)
template <class PubSub, class T>
bool receive(const std::uint8_t* data, std::size_t size, T& out) {
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  bcnav::wire::GuardedType<PubSub> type;
  return type.deserialize(&payload, &out);
}

// The monitor as the controller configures it, and once more accepting any ray count and the
// network's 64 x 64 input (the default learner's frames).
fc::MonitorConfig config(bool small) {
  fc::MonitorConfig c;
  if (small) {
    c.image_width = 64;
    c.image_height = 64;
  } else {
    c.expected_rays = 24;
  }
  return c;
}

void scan(const msg::LaserScan& m) {
  static hal::ScanData s;  // large: not on the stack
  s = hal::ScanData{};
  hal::dds::to_hal(m, s);
  for (const bool small : {false, true}) {
    fc::InputMonitor mon(config(small));
    mon.check_scan(s, true, s.stamp_ns);
    if (mon.fault(fc::Input::kScanner) == fc::Fault::kNone) {
      check(s.count >= 1 && s.count <= hal::kMaxRays, "an accepted scan's ray count");
      check(std::isfinite(s.angle_increment_rad) && std::isfinite(s.angle_min_rad),
            "an accepted scan's geometry");
      for (std::uint32_t i = 0; i < s.count; ++i) {
        check(std::isfinite(s.ranges_m[i]) && s.ranges_m[i] >= 0.f, "an accepted range");
      }
    } else {
      check(mon.reason(fc::Input::kScanner)[0] != '\0', "a scanner fault without a reason");
    }
  }
}

void image(const msg::CameraFrame& m) {
  static hal::ImageData f;
  f = hal::ImageData{};
  hal::dds::to_hal(m, f);
  for (const bool small : {false, true}) {
    fc::InputMonitor mon(config(small));
    mon.check_image(f, true, f.stamp_ns);
    if (mon.fault(fc::Input::kCamera) == fc::Fault::kNone) {
      const fc::MonitorConfig& c = mon.config();
      check(f.width == c.image_width && f.height == c.image_height, "an accepted frame's size");
      check(f.step_bytes >= std::size_t{f.width} * 3, "an accepted frame's step");
      check(std::size_t{f.step_bytes} * f.height <= hal::kMaxImageBytes,
            "an accepted frame fits the buffer");
      static hal::ImageData packed;
      packed = f;
      fc::pack_rows(packed);
      check(packed.step_bytes == std::size_t{f.width} * 3, "a packed frame's step");
      touch(packed);
    } else {
      check(mon.reason(fc::Input::kCamera)[0] != '\0', "a camera fault without a reason");
    }
  }
}

void pose(const msg::Pose2D& m) {
  hal::PoseData p;
  hal::dds::to_hal(m, p);
  fc::InputMonitor mon(config(false));
  mon.check_pose(p, true, p.stamp_ns);
  if (mon.fault(fc::Input::kPose) == fc::Fault::kNone) {
    check(std::isfinite(p.x_m) && std::isfinite(p.y_m) && std::isfinite(p.yaw_rad),
          "an accepted pose is finite");
  }
}

void contact(const msg::Contact& m) {
  hal::dds::ContactTracker t;
  t.add(m);
  t.add(m);  // a repeated event
  touch(t.data());
}

void drive(const msg::DriveCommand& m) {
  // As sim_backend/node/sim_node.cpp's to_drive_input.
  sim::DriveInput in;
  in.seq = m.header().seq();
  in.answers_tick = m.answers_tick();
  in.session = m.session();
  in.linear_mps = m.linear_mps();
  in.angular_rps = m.angular_rps();
  in.stop = (m.flags() & msg::DRIVE_FLAG_STOP) != 0;
  sim::CommandTracker lockstep;
  const sim::CommandVerdict v = lockstep.on_lockstep(in, in.answers_tick, false);
  if (v == sim::CommandVerdict::kAccepted) {
    check(std::isfinite(in.linear_mps) && std::isfinite(in.angular_rps),
          "an accepted command is finite");
  }
  (void)lockstep.on_lockstep(in, in.answers_tick, true);
  sim::CommandTracker realtime;
  (void)realtime.on_realtime(in);
  (void)realtime.on_realtime(in);
  check(realtime.stats().received == 2, "the real-time tracker counts what it received");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t kind = data[0] % 8;
  ++data;
  --size;
  switch (kind) {
    case 0: {
      static msg::LaserScan m;
      m = msg::LaserScan();
      if (receive<msg::LaserScanPubSubType>(data, size, m)) scan(m);
      break;
    }
    case 1: {
      static msg::CameraFrame m;  // 192 KiB
      m = msg::CameraFrame();
      if (receive<msg::CameraFramePubSubType>(data, size, m)) image(m);
      break;
    }
    case 2: {
      msg::Pose2D m;
      if (receive<msg::Pose2DPubSubType>(data, size, m)) pose(m);
      break;
    }
    case 3: {
      msg::Contact m;
      if (receive<msg::ContactPubSubType>(data, size, m)) contact(m);
      break;
    }
    case 4: {
      msg::SimTick m;
      if (receive<msg::SimTickPubSubType>(data, size, m)) touch(m);
      break;
    }
    case 5: {
      msg::DriveCommand m;
      if (receive<msg::DriveCommandPubSubType>(data, size, m)) drive(m);
      break;
    }
    case 6: {
      static msg::Activations m;
      m = msg::Activations();
      if (receive<msg::ActivationsPubSubType>(data, size, m)) touch(m);
      break;
    }
    default: {
      static msg::ControllerStatus m;
      m = msg::ControllerStatus();
      if (receive<msg::ControllerStatusPubSubType>(data, size, m)) {
        check(std::strlen(m.mode().c_str()) <= m.mode().max_size, "status mode length");
        check(std::strlen(m.failsafe_reason().c_str()) <= m.failsafe_reason().max_size,
              "status reason length");
      }
      break;
    }
  }
  return 0;
}
