#include "tools/replay/republisher.hpp"

#include "bcnav_msgs/ActivationsPubSubTypes.h"
#include "bcnav_msgs/CameraFramePubSubTypes.h"
#include "bcnav_msgs/ContactPubSubTypes.h"
#include "bcnav_msgs/ControllerStatusPubSubTypes.h"
#include "bcnav_msgs/DriveCommandPubSubTypes.h"
#include "bcnav_msgs/LaserScanPubSubTypes.h"
#include "bcnav_msgs/Pose2DPubSubTypes.h"
#include "bcnav_msgs/SimTickPubSubTypes.h"
#include "hal/replay/cdr_decode.hpp"

namespace bcnav::tools::replay {

namespace {

template <class PubSubType>
class Republisher final : public TopicRepublisher {
 public:
  Republisher(wire::Participant& p, wire::TopicId id)
      : writer_(p, id), decoded_(std::make_unique<typename PubSubType::type>()) {}
  std::int64_t decode(const std::string& source,
                      const bcnav::hal::replay::RecordedMessage& m) override {
    bcnav::hal::replay::decode_cdr(type_, source, m, *decoded_);
    return decoded_->header().stamp_ns();  // every bcnav type begins with its SampleHeader
  }
  bool publish() override {
    return writer_.publish([&](typename PubSubType::type& s) { s = *decoded_; });
  }
  const wire::MatchCounter& matches() const override { return writer_; }
  bool flush(std::chrono::milliseconds timeout) override {
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count();
    return writer_.raw().wait_for_acknowledgments(
               eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(ns / 1'000'000'000),
                                              static_cast<std::uint32_t>(ns % 1'000'000'000))) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }

 private:
  wire::Writer<PubSubType> writer_;
  PubSubType type_;
  std::unique_ptr<typename PubSubType::type> decoded_;  // 192 KiB for a camera frame
};

}  // namespace

std::unique_ptr<TopicRepublisher> make_republisher(wire::Participant& p, wire::TopicId id) {
  using wire::TopicId;
  switch (id) {
    case TopicId::kScan:
      return std::make_unique<Republisher<msg::LaserScanPubSubType>>(p, id);
    case TopicId::kCamera:
      return std::make_unique<Republisher<msg::CameraFramePubSubType>>(p, id);
    case TopicId::kPose:
      return std::make_unique<Republisher<msg::Pose2DPubSubType>>(p, id);
    case TopicId::kContact:
      return std::make_unique<Republisher<msg::ContactPubSubType>>(p, id);
    case TopicId::kClock:
      return std::make_unique<Republisher<msg::SimTickPubSubType>>(p, id);
    case TopicId::kDrive:
      return std::make_unique<Republisher<msg::DriveCommandPubSubType>>(p, id);
    case TopicId::kActivations:
      return std::make_unique<Republisher<msg::ActivationsPubSubType>>(p, id);
    case TopicId::kStatus:
      return std::make_unique<Republisher<msg::ControllerStatusPubSubType>>(p, id);
  }
  return nullptr;
}

std::optional<wire::TopicId> parse_topic(std::string_view name) {
  if (auto id = wire::find_topic(name)) return id;
  return wire::find_topic("bcnav/" + std::string(name));
}

}  // namespace bcnav::tools::replay
