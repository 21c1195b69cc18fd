// The endpoints of each role on the bcnav wire, listed once: the simulation's side writes the
// sensor topics and the clock and reads the drive commands; the controller's side reads those
// and writes the drive commands and its telemetry. bcnav-sim, bcnav-replay's lockstep mode and
// the tests' fake simulation take the simulation's role; the controller's DDS board and the
// lockstep test peer take the controller's. The topics' names, types and QoS are the topic
// table's (topics.hpp); what flows when is docs/topics.md.
//
// Handlers run on the middleware's listener threads; a sample reference is only valid during
// the call (it may be a loan of shared memory). Endpoints are created in the order they are
// declared and destroyed in the reverse order, readers first, so no listener runs while its
// role's writers go.
#pragma once

#include <array>
#include <chrono>
#include <functional>
#include <memory>
#include <string_view>
#include <vector>

#include "bcnav_msgs/ActivationsPubSubTypes.h"
#include "bcnav_msgs/CameraFramePubSubTypes.h"
#include "bcnav_msgs/ContactPubSubTypes.h"
#include "bcnav_msgs/ControllerStatusPubSubTypes.h"
#include "bcnav_msgs/DriveCommandPubSubTypes.h"
#include "bcnav_msgs/LaserScanPubSubTypes.h"
#include "bcnav_msgs/Pose2DPubSubTypes.h"
#include "bcnav_msgs/SimTickPubSubTypes.h"
#include "idl/wire/participant.hpp"

namespace bcnav::wire {

// The topics each role writes and reads, listed once: the endpoints below are checked against
// these lists when they are made, and the DDS-Security permissions are generated from them.
inline constexpr std::array<TopicId, 5> kSimWrites{TopicId::kScan, TopicId::kCamera, TopicId::kPose,
                                                   TopicId::kContact, TopicId::kClock};
inline constexpr std::array<TopicId, 1> kSimReads{TopicId::kDrive};
inline constexpr std::array<TopicId, 3> kControllerWrites{TopicId::kDrive, TopicId::kActivations,
                                                          TopicId::kStatus};
inline constexpr std::array<TopicId, 5> kControllerReads = kSimWrites;

// What each DDS-Security identity (participant.hpp, kSecureIdentities) may publish and
// subscribe to. sim: the simulation's role (bcnav-sim; bcnav-replay, which plays it); controller:
// the controller's; recorder and inspector (bcnav-record; bcnav-topic and bcnav-experiment's
// monitor): every topic read, none written. tools/make-secure-dir.sh writes the permissions
// documents from this list (`bcnav-topic roles` prints it).
struct SecurityRole {
  std::string_view identity;
  std::vector<TopicId> publishes;
  std::vector<TopicId> subscribes;
};
const std::vector<SecurityRole>& security_roles();

// The simulation's side: one writer per sensor topic and the clock, the drive reader.
struct SimEndpoints {
  using DriveHandler = std::function<void(const msg::DriveCommand&)>;

  SimEndpoints(const ParticipantOptions& participant_options, DriveHandler on_drive);

  // What the simulation waits for before tick 0 (docs/topics.md, lockstep protocol): the
  // controller's drive writer, and at least `min_readers` readers on each of clock, scan and
  // pose.
  bool controller_matched(int min_readers) const;
  // Waits until every matched reader acknowledged what the sensor and clock writers published,
  // all of them within the one `budget` (a writer whose readers acknowledge only with the next
  // heartbeat would otherwise cost a budget each). Samples in flight at exit are not lost.
  void wait_for_acknowledgments(std::chrono::nanoseconds budget);

  Participant participant;
  Writer<msg::LaserScanPubSubType> scan;
  Writer<msg::CameraFramePubSubType> camera;
  Writer<msg::Pose2DPubSubType> pose;
  Writer<msg::ContactPubSubType> contact;
  Writer<msg::SimTickPubSubType> clock;
  Reader<msg::DriveCommandPubSubType> drive;
};

// The controller's side: the drive writer, optionally the telemetry writers, one reader per
// sensor topic (the camera optional) and the clock reader.
struct ControllerEndpoints {
  struct Handlers {
    std::function<void(const msg::LaserScan&)> on_scan;
    std::function<void(const msg::CameraFrame&)> on_camera;  // only with Options::camera
    std::function<void(const msg::Pose2D&)> on_pose;
    std::function<void(const msg::Contact&)> on_contact;
    std::function<void(const msg::SimTick&)> on_tick;
  };
  struct Options {
    ParticipantOptions participant;
    bool camera = true;     // read bcnav/camera (a peer that needs no frames saves their traffic)
    bool telemetry = true;  // write bcnav/activations and bcnav/status
  };

  // Throws std::invalid_argument when a handler of a reader it creates is missing.
  ControllerEndpoints(const Options& options, Handlers handlers);

  Participant participant;
  Writer<msg::DriveCommandPubSubType> drive;
  std::unique_ptr<Writer<msg::ActivationsPubSubType>> activations;  // with Options::telemetry
  std::unique_ptr<Writer<msg::ControllerStatusPubSubType>> status;  // with Options::telemetry
  Reader<msg::LaserScanPubSubType> scan;
  std::unique_ptr<Reader<msg::CameraFramePubSubType>> camera;  // with Options::camera
  Reader<msg::Pose2DPubSubType> pose;
  Reader<msg::ContactPubSubType> contact;
  Reader<msg::SimTickPubSubType> clock;
};

}  // namespace bcnav::wire
