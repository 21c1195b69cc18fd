// The DDS graph of a domain as discovery reports it: every topic, its type name(s) and every
// writer and reader with the QoS it announced. Filled from DomainParticipantListener callbacks
// (on_participant_discovery / on_publisher_discovery / on_subscriber_discovery), never from the
// bcnav topic table, so it shows what is really on the wire, including foreign participants.
//
// Thread safety: the callbacks arrive on Fast DDS's discovery threads; every public method
// takes the internal mutex, and snapshot() returns a copy the caller owns.
#pragma once

#include <fastdds/rtps/common/Guid.h>
#include <fastdds/rtps/participant/ParticipantDiscoveryInfo.h>
#include <fastdds/rtps/reader/ReaderDiscoveryInfo.h>
#include <fastdds/rtps/writer/WriterDiscoveryInfo.h>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <fastdds/dds/core/policy/QosPolicies.hpp>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace bcnav::tools::introspect {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

enum class EndpointKind { kWriter, kReader };

// The QoS an endpoint announced in discovery (the subset that decides matching and delivery).
// History is not part of the standard discovery data: for writers Fast DDS announces the
// DurabilityService history (kind/depth), which bcnav's writers leave at the default, so
// `history_announced` says whether the kind/depth below come from the wire at all.
struct EndpointQos {
  dds::ReliabilityQosPolicyKind reliability = dds::BEST_EFFORT_RELIABILITY_QOS;
  dds::DurabilityQosPolicyKind durability = dds::VOLATILE_DURABILITY_QOS;
  bool history_announced = false;
  dds::HistoryQosPolicyKind history = dds::KEEP_LAST_HISTORY_QOS;
  std::int32_t depth = 1;
  dds::OwnershipQosPolicyKind ownership = dds::SHARED_OWNERSHIP_QOS;
  std::uint32_t ownership_strength = 0;  // writers only
  eprosima::fastrtps::Duration_t deadline = eprosima::fastrtps::c_TimeInfinite;
  dds::LivelinessQosPolicyKind liveliness = dds::AUTOMATIC_LIVELINESS_QOS;
  eprosima::fastrtps::Duration_t liveliness_lease = eprosima::fastrtps::c_TimeInfinite;
  std::vector<std::string> partitions;
  dds::DataSharingKind data_sharing = dds::DataSharingKind::OFF;
  std::vector<dds::DataRepresentationId_t> representations;  // empty: not announced (XCDR1)
};

struct EndpointInfo {
  EndpointKind kind = EndpointKind::kWriter;
  rtps::GUID_t guid;
  std::string topic;
  std::string type_name;
  std::string participant_name;       // empty until the participant itself is discovered
  bool keyed = false;                 // WITH_KEY topic kind
  bool has_type_information = false;  // XTypes TypeInformation carried in discovery
  bool has_type_object = false;       // a TypeObject (v1) carried in discovery
  bool local = false;                 // belongs to the participant that observes the graph
  EndpointQos qos;
};

struct TopicInfo {
  std::string name;
  std::set<std::string> type_names;  // more than one is itself a problem worth showing
  std::vector<EndpointInfo> writers;
  std::vector<EndpointInfo> readers;
};

struct ParticipantInfo {
  rtps::GuidPrefix_t prefix;
  std::string name;
};

std::string to_string(const rtps::GUID_t& guid);
std::string to_string(dds::ReliabilityQosPolicyKind k);
std::string to_string(dds::DurabilityQosPolicyKind k);
std::string to_string(dds::HistoryQosPolicyKind k);
std::string to_string(dds::OwnershipQosPolicyKind k);
std::string to_string(dds::LivelinessQosPolicyKind k);
std::string to_string(dds::DataSharingKind k);
std::string to_string(const eprosima::fastrtps::Duration_t& d);  // "inf" or seconds
// One line: "RELIABLE VOLATILE KEEP_LAST(4) SHARED deadline=inf ..."
std::string describe(const EndpointQos& qos);

class DomainGraph {
 public:
  // Feed from the DomainParticipantListener callbacks (IntrospectionParticipant does this).
  void on_participant(const rtps::ParticipantDiscoveryInfo& info);
  void on_writer(const rtps::WriterDiscoveryInfo& info);
  void on_reader(const rtps::ReaderDiscoveryInfo& info);
  // Endpoints whose GUID prefix is `prefix` are marked local (the observer's own readers).
  void add_local_prefix(const rtps::GuidPrefix_t& prefix);

  // Every topic with at least one endpoint, sorted by name. With include_local = false the
  // observer's own endpoints (for example the raw readers of bcnav-topic) are left out.
  std::vector<TopicInfo> snapshot(bool include_local = false) const;
  std::optional<TopicInfo> topic(const std::string& name, bool include_local = false) const;
  std::vector<ParticipantInfo> participants() const;

  // Block until at least one (non-local) topic is known; false on timeout.
  bool wait_for_topics(std::chrono::milliseconds timeout) const;
  // Block until `topic` has at least one (non-local) writer; false on timeout.
  bool wait_for_writer(const std::string& topic, std::chrono::milliseconds timeout) const;
  // Block until the set of topics stops changing for `quiet` (or `timeout` passes): discovery
  // trickles in, and `list` wants everything, not just the first participant's endpoints.
  void wait_until_settled(std::chrono::milliseconds quiet, std::chrono::milliseconds timeout) const;

 private:
  void upsert(EndpointInfo e);
  void remove(const rtps::GUID_t& guid);
  std::vector<TopicInfo> snapshot_locked(bool include_local) const;

  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::map<rtps::GUID_t, EndpointInfo> endpoints_;
  std::map<rtps::GuidPrefix_t, std::string> participant_names_;
  std::set<rtps::GuidPrefix_t> local_prefixes_;
  std::uint64_t generation_ = 0;  // bumped on every change, for wait_until_settled
  std::chrono::steady_clock::time_point last_change_ = std::chrono::steady_clock::now();
};

}  // namespace bcnav::tools::introspect
