#include "idl/wire/endpoints.hpp"

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>

namespace bcnav::wire {

namespace {

// A reader's callback from a role's handler, which does not take the SampleInfo.
template <class Sample>
auto forward_to(std::function<void(const Sample&)> handler, const char* name) {
  if (!handler) {
    throw std::invalid_argument(std::string("bcnav::wire endpoints: no handler ") + name);
  }
  return [handler = std::move(handler)](const Sample& s, const dds::SampleInfo&) { handler(s); };
}

// Throws std::logic_error when an endpoint's topic is not in its role's list (security_roles()
// would then refuse it with security on).
template <std::size_t N>
void check_role(const char* role, const std::array<TopicId, N>& list, const TopicSpec& topic) {
  if (std::find(list.begin(), list.end(), topic.id) == list.end()) {
    throw std::logic_error(std::string("bcnav::wire endpoints: ") + std::string(topic.name) +
                           " is not in the " + role + " role's list (endpoints.hpp)");
  }
}

std::vector<TopicId> all_topics() {
  std::vector<TopicId> ids;
  for (const TopicSpec& t : kTopics) ids.push_back(t.id);
  return ids;
}

}  // namespace

const std::vector<SecurityRole>& security_roles() {
  static const std::vector<SecurityRole> roles{
      {"sim", {kSimWrites.begin(), kSimWrites.end()}, {kSimReads.begin(), kSimReads.end()}},
      {"controller",
       {kControllerWrites.begin(), kControllerWrites.end()},
       {kControllerReads.begin(), kControllerReads.end()}},
      {"recorder", {}, all_topics()},
      {"inspector", {}, all_topics()},
  };
  return roles;
}

SimEndpoints::SimEndpoints(const ParticipantOptions& participant_options, DriveHandler on_drive)
    : participant(participant_options),
      scan(participant, TopicId::kScan),
      camera(participant, TopicId::kCamera),
      pose(participant, TopicId::kPose),
      contact(participant, TopicId::kContact),
      clock(participant, TopicId::kClock),
      drive(participant, TopicId::kDrive, forward_to(std::move(on_drive), "on_drive")) {
  for (const TopicSpec* t :
       {&scan.topic(), &camera.topic(), &pose.topic(), &contact.topic(), &clock.topic()}) {
    check_role("sim", kSimWrites, *t);
  }
  check_role("sim", kSimReads, drive.topic());
}

bool SimEndpoints::controller_matched(int min_readers) const {
  return drive.current() > 0 && clock.current() >= min_readers && scan.current() >= min_readers &&
         pose.current() >= min_readers;
}

void SimEndpoints::wait_for_acknowledgments(std::chrono::nanoseconds budget) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point deadline = Clock::now() + budget;
  for (dds::DataWriter* writer :
       {&scan.raw(), &camera.raw(), &pose.raw(), &contact.raw(), &clock.raw()}) {
    const std::int64_t left_ns = std::max<std::int64_t>(
        0, std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - Clock::now()).count());
    writer->wait_for_acknowledgments(
        eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(left_ns / 1'000'000'000),
                                       static_cast<std::uint32_t>(left_ns % 1'000'000'000)));
  }
}

ControllerEndpoints::ControllerEndpoints(const Options& options, Handlers handlers)
    : participant(options.participant),
      drive(participant, TopicId::kDrive),
      activations(options.telemetry ? std::make_unique<Writer<msg::ActivationsPubSubType>>(
                                          participant, TopicId::kActivations)
                                    : nullptr),
      status(options.telemetry ? std::make_unique<Writer<msg::ControllerStatusPubSubType>>(
                                     participant, TopicId::kStatus)
                               : nullptr),
      scan(participant, TopicId::kScan, forward_to(std::move(handlers.on_scan), "on_scan")),
      camera(options.camera ? std::make_unique<Reader<msg::CameraFramePubSubType>>(
                                  participant, TopicId::kCamera,
                                  forward_to(std::move(handlers.on_camera), "on_camera"))
                            : nullptr),
      pose(participant, TopicId::kPose, forward_to(std::move(handlers.on_pose), "on_pose")),
      contact(participant, TopicId::kContact,
              forward_to(std::move(handlers.on_contact), "on_contact")),
      clock(participant, TopicId::kClock, forward_to(std::move(handlers.on_tick), "on_tick")) {
  check_role("controller", kControllerWrites, drive.topic());
  if (activations) check_role("controller", kControllerWrites, activations->topic());
  if (status) check_role("controller", kControllerWrites, status->topic());
  for (const TopicSpec* t : {&scan.topic(), &pose.topic(), &contact.topic(), &clock.topic()}) {
    check_role("controller", kControllerReads, *t);
  }
  if (camera) check_role("controller", kControllerReads, camera->topic());
}

}  // namespace bcnav::wire
