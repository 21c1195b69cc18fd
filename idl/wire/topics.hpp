// The topic table: name, type and QoS of every bcnav topic. This is the wire contract shared
// by the simulation, the controller's DDS HAL and the tools; docs/topics.md describes it.
#pragma once

#include <array>
#include <cstdint>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <optional>
#include <string_view>

namespace bcnav::wire {

enum class TopicId : std::uint8_t {
  kScan,
  kCamera,
  kPose,
  kContact,
  kClock,
  kDrive,
  kActivations,
  kStatus,
};

struct TopicSpec {
  TopicId id;
  std::string_view name;       // DDS topic name
  std::string_view type_name;  // fully qualified IDL type
  bool reliable;
  bool transient_local;  // late joiners get the last `depth` samples
  std::int32_t depth;    // KEEP_LAST depth
  bool data_sharing;     // large plain samples: deliver through shared memory, loaned
};

inline constexpr std::array<TopicSpec, 8> kTopics{{
    {TopicId::kScan, "bcnav/scan", "bcnav::msg::LaserScan", true, false, 4, false},
    {TopicId::kCamera, "bcnav/camera", "bcnav::msg::CameraFrame", true, false, 2, true},
    {TopicId::kPose, "bcnav/pose", "bcnav::msg::Pose2D", true, false, 4, false},
    {TopicId::kContact, "bcnav/contact", "bcnav::msg::Contact", true, false, 32, false},
    {TopicId::kClock, "bcnav/clock", "bcnav::msg::SimTick", true, true, 1, false},
    {TopicId::kDrive, "bcnav/drive", "bcnav::msg::DriveCommand", true, false, 4, false},
    {TopicId::kActivations, "bcnav/activations", "bcnav::msg::Activations", true, false, 4, false},
    {TopicId::kStatus, "bcnav/status", "bcnav::msg::ControllerStatus", true, true, 1, false},
}};

const TopicSpec& spec(TopicId id);
std::optional<TopicId> find_topic(std::string_view name);

eprosima::fastdds::dds::DataWriterQos writer_qos(const TopicSpec& topic);
eprosima::fastdds::dds::DataReaderQos reader_qos(const TopicSpec& topic);

}  // namespace bcnav::wire
