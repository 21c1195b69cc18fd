// Rebuilds the lockstep ticks of a recording: which sensor samples the controller had when it
// answered each SimTick. Shared by the replay board (which converts them to HAL data) and
// bcnav-replay dds --lockstep (which republishes them), so both replay the same ticks.
//
// The rules are the DDS board's tick gate (hal/dds/tick_gate.hpp), applied to the recorder's
// receive order instead of the controller's:
//  - a tick consists of the samples stamped with its stamp on the topics its `published` bits
//    list; the topics are separate writers, so a sample may be recorded after its SimTick, and
//    a tick is released once each listed topic has a sample at (or past) the tick's stamp;
//  - a SimTick with a tick number already seen (the simulation's resend while it waited) is not
//    a new tick; it is counted, and since contacts are not resent it stops a pending tick from
//    waiting for them;
//  - a newer SimTick releases a pending one with what it has (counted incomplete): the
//    controller saw no new sample on that topic either;
//  - contacts are events: every contact stamped at or before the tick goes with it, in order;
//  - the controller's recorded DriveCommands are handed on by the tick they answer.
// Samples are decoded into a few preallocated slots per topic, so nothing grows with the
// length of the recording.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <vector>

#include "bcnav_msgs/ActivationsPubSubTypes.h"
#include "bcnav_msgs/CameraFramePubSubTypes.h"
#include "bcnav_msgs/ContactPubSubTypes.h"
#include "bcnav_msgs/ControllerStatusPubSubTypes.h"
#include "bcnav_msgs/DriveCommandPubSubTypes.h"
#include "bcnav_msgs/LaserScanPubSubTypes.h"
#include "bcnav_msgs/Pose2DPubSubTypes.h"
#include "bcnav_msgs/SimTickPubSubTypes.h"
#include "hal/replay/message_source.hpp"

namespace bcnav::hal::replay {

// In the order of the SimTick.published bits (PUBLISHED_SCAN = 1 << kScan, ...).
enum Stream : std::uint8_t { kScan = 0, kPose, kCamera, kContact };
inline constexpr std::size_t kStreams = 4;
const char* topic_of(Stream s);  // "bcnav/scan", ...

struct AssembledTick {
  const msg::SimTick* tick = nullptr;    // the first copy of this tick
  std::uint64_t message_index = 0;       // of that SimTick in the recording
  const msg::LaserScan* scan = nullptr;  // nullptr: not listed, or listed and not recorded
  const msg::Pose2D* pose = nullptr;
  const msg::CameraFrame* camera = nullptr;
  std::span<const msg::Contact> contacts;
  std::uint8_t missing = 0;  // bits of listed topics whose sample the recording lacks
};

struct AssemblerCounters {
  std::uint64_t messages = 0;
  std::uint64_t ticks = 0;
  std::uint64_t repeated = 0;    // SimTicks seen again (resends)
  std::uint64_t backwards = 0;   // SimTicks older than the newest tick (ignored)
  std::uint64_t incomplete = 0;  // ticks released without a listed sample
  std::uint64_t drive_commands = 0;
  std::uint64_t other = 0;  // messages on topics replay does not use (activations, status, ...)
};

class TickSink {
 public:
  virtual ~TickSink() = default;
  // A tick, complete. The pointers are valid during the call. Return false to stop reading.
  virtual bool on_tick(const AssembledTick& tick) = 0;
  virtual void on_recorded_drive(const msg::DriveCommand& command) = 0;
};

class TickAssembler {
 public:
  TickAssembler(std::string source_name, TickSink& sink);
  ~TickAssembler();
  TickAssembler(const TickAssembler&) = delete;
  TickAssembler& operator=(const TickAssembler&) = delete;

  // One recorded message, in order. Throws ReplayError on an undecodable message, a type that
  // does not match its topic, a real-time recording, or a tick listing a topic the recording
  // lacks. Returns false once the sink asked to stop.
  bool add(const RecordedMessage& m);
  // The end of the recording: releases the pending tick. Throws ReplayError when there was no
  // SimTick at all.
  bool finish();
  const AssemblerCounters& counters() const { return counters_; }

 private:
  struct Slots;
  bool on_clock(const RecordedMessage& m);
  bool release();
  bool ready() const;
  [[noreturn]] void fail_missing_topic(Stream s) const;

  std::string source_;
  TickSink& sink_;
  std::unique_ptr<Slots> slots_;
  std::optional<std::uint64_t> pending_index_;  // message index of the pending SimTick
  std::optional<std::uint64_t> newest_tick_;    // released or pending
  std::uint8_t waived_ = 0;                     // listed bits no longer waited for
  std::array<bool, kStreams> seen_{};           // any message on the topic so far
  std::set<std::string> topics_;                // every topic seen, for error messages
  AssemblerCounters counters_;
  bool stopped_ = false;
};

}  // namespace bcnav::hal::replay
