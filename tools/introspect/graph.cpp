// DomainGraph: the discovered endpoints of a domain, keyed by GUID, grouped into topics on
// demand (see graph.hpp).
#include "tools/introspect/graph.hpp"

#include <fastdds/rtps/builtin/data/ParticipantProxyData.h>
#include <fastdds/rtps/builtin/data/ReaderProxyData.h>
#include <fastdds/rtps/builtin/data/WriterProxyData.h>

#include <algorithm>
#include <cstdio>
#include <sstream>

namespace bcnav::tools::introspect {

std::string to_string(const rtps::GUID_t& guid) {
  std::ostringstream os;
  os << guid;
  return os.str();
}

std::string to_string(dds::ReliabilityQosPolicyKind k) {
  return k == dds::RELIABLE_RELIABILITY_QOS ? "RELIABLE" : "BEST_EFFORT";
}

std::string to_string(dds::DurabilityQosPolicyKind k) {
  switch (k) {
    case dds::VOLATILE_DURABILITY_QOS:
      return "VOLATILE";
    case dds::TRANSIENT_LOCAL_DURABILITY_QOS:
      return "TRANSIENT_LOCAL";
    case dds::TRANSIENT_DURABILITY_QOS:
      return "TRANSIENT";
    case dds::PERSISTENT_DURABILITY_QOS:
      return "PERSISTENT";
  }
  return "?";
}

std::string to_string(dds::HistoryQosPolicyKind k) {
  return k == dds::KEEP_ALL_HISTORY_QOS ? "KEEP_ALL" : "KEEP_LAST";
}

std::string to_string(dds::OwnershipQosPolicyKind k) {
  return k == dds::EXCLUSIVE_OWNERSHIP_QOS ? "EXCLUSIVE" : "SHARED";
}

std::string to_string(dds::LivelinessQosPolicyKind k) {
  switch (k) {
    case dds::AUTOMATIC_LIVELINESS_QOS:
      return "AUTOMATIC";
    case dds::MANUAL_BY_PARTICIPANT_LIVELINESS_QOS:
      return "MANUAL_BY_PARTICIPANT";
    case dds::MANUAL_BY_TOPIC_LIVELINESS_QOS:
      return "MANUAL_BY_TOPIC";
  }
  return "?";
}

std::string to_string(dds::DataSharingKind k) {
  switch (k) {
    case dds::DataSharingKind::AUTO:
      return "AUTO";
    case dds::DataSharingKind::ON:
      return "ON";
    case dds::DataSharingKind::OFF:
      return "OFF";
  }
  return "?";
}

std::string to_string(const eprosima::fastrtps::Duration_t& d) {
  if (d == eprosima::fastrtps::c_TimeInfinite) return "inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3fs", static_cast<double>(d.to_ns()) * 1e-9);
  return buf;
}

std::string describe(const EndpointQos& q) {
  std::ostringstream os;
  os << to_string(q.reliability) << ' ' << to_string(q.durability);
  if (q.history_announced) {
    os << ' ' << to_string(q.history);
    if (q.history == dds::KEEP_LAST_HISTORY_QOS) os << '(' << q.depth << ')';
  }
  os << ' ' << to_string(q.ownership);
  if (q.ownership == dds::EXCLUSIVE_OWNERSHIP_QOS)
    os << "(strength " << q.ownership_strength << ')';
  os << " deadline=" << to_string(q.deadline) << " liveliness=" << to_string(q.liveliness) << '/'
     << to_string(q.liveliness_lease) << " data_sharing=" << to_string(q.data_sharing);
  if (!q.partitions.empty()) {
    os << " partitions=";
    for (std::size_t i = 0; i < q.partitions.size(); ++i) os << (i ? "," : "") << q.partitions[i];
  }
  if (!q.representations.empty()) {
    os << " representation=";
    for (std::size_t i = 0; i < q.representations.size(); ++i) {
      os << (i ? "," : "")
         << (q.representations[i] == dds::XCDR2_DATA_REPRESENTATION ? "XCDR2"
             : q.representations[i] == dds::XML_DATA_REPRESENTATION ? "XML"
                                                                    : "XCDR1");
    }
  }
  return os.str();
}

namespace {

// The policies both endpoint kinds announce.
template <class RtpsQos>
EndpointQos common_qos(const RtpsQos& q) {
  EndpointQos out;
  out.reliability = q.m_reliability.kind;
  out.durability = q.m_durability.kind;
  out.ownership = q.m_ownership.kind;
  out.deadline = q.m_deadline.period;
  out.liveliness = q.m_liveliness.kind;
  out.liveliness_lease = q.m_liveliness.lease_duration;
  out.partitions = q.m_partition.names();
  out.data_sharing = q.data_sharing.kind();
  out.representations = q.representation.m_value;
  return out;
}

template <class ProxyData>
void fill_common(EndpointInfo& e, const ProxyData& d) {
  e.guid = d.guid();
  e.topic = d.topicName().to_string();
  e.type_name = d.typeName().to_string();
  e.keyed = d.topicKind() == rtps::WITH_KEY;
  e.has_type_information = d.has_type_information() && d.type_information().assigned();
  e.has_type_object = d.has_type() && d.type().m_type_object._d() != 0;
}

}  // namespace

void DomainGraph::on_participant(const rtps::ParticipantDiscoveryInfo& info) {
  std::lock_guard lock(mutex_);
  const auto& prefix = info.info.m_guid.guidPrefix;
  if (info.status == rtps::ParticipantDiscoveryInfo::REMOVED_PARTICIPANT ||
      info.status == rtps::ParticipantDiscoveryInfo::DROPPED_PARTICIPANT) {
    participant_names_.erase(prefix);
    // The participant's endpoints go with it (Fast DDS does not always report each one).
    std::erase_if(endpoints_, [&](const auto& kv) { return kv.first.guidPrefix == prefix; });
  } else {
    const std::string name = info.info.m_participantName.to_string();
    participant_names_[prefix] = name;
    for (auto& [guid, e] : endpoints_) {
      if (guid.guidPrefix == prefix) e.participant_name = name;
    }
  }
  ++generation_;
  last_change_ = std::chrono::steady_clock::now();
  changed_.notify_all();
}

void DomainGraph::on_writer(const rtps::WriterDiscoveryInfo& info) {
  if (info.status == rtps::WriterDiscoveryInfo::REMOVED_WRITER) {
    remove(info.info.guid());
    return;
  }
  EndpointInfo e;
  e.kind = EndpointKind::kWriter;
  fill_common(e, info.info);
  const auto& q = info.info.m_qos;
  e.qos = common_qos(q);
  e.qos.ownership_strength = q.m_ownershipStrength.value;
  // DurabilityService carries a history; a non-default one is the writer's real setting.
  e.qos.history = q.m_durabilityService.history_kind;
  e.qos.depth = q.m_durabilityService.history_depth;
  e.qos.history_announced = !(e.qos.history == dds::KEEP_LAST_HISTORY_QOS && e.qos.depth == 1);
  upsert(std::move(e));
}

void DomainGraph::on_reader(const rtps::ReaderDiscoveryInfo& info) {
  if (info.status == rtps::ReaderDiscoveryInfo::REMOVED_READER) {
    remove(info.info.guid());
    return;
  }
  EndpointInfo e;
  e.kind = EndpointKind::kReader;
  fill_common(e, info.info);
  e.qos = common_qos(info.info.m_qos);
  upsert(std::move(e));
}

void DomainGraph::add_local_prefix(const rtps::GuidPrefix_t& prefix) {
  std::lock_guard lock(mutex_);
  local_prefixes_.insert(prefix);
  for (auto& [guid, e] : endpoints_) e.local = e.local || guid.guidPrefix == prefix;
}

void DomainGraph::upsert(EndpointInfo e) {
  std::lock_guard lock(mutex_);
  if (auto it = participant_names_.find(e.guid.guidPrefix); it != participant_names_.end()) {
    e.participant_name = it->second;
  }
  e.local = local_prefixes_.count(e.guid.guidPrefix) > 0;
  const rtps::GUID_t guid = e.guid;
  endpoints_[guid] = std::move(e);
  ++generation_;
  last_change_ = std::chrono::steady_clock::now();
  changed_.notify_all();
}

void DomainGraph::remove(const rtps::GUID_t& guid) {
  std::lock_guard lock(mutex_);
  endpoints_.erase(guid);
  ++generation_;
  last_change_ = std::chrono::steady_clock::now();
  changed_.notify_all();
}

std::vector<TopicInfo> DomainGraph::snapshot_locked(bool include_local) const {
  std::map<std::string, TopicInfo> topics;
  for (const auto& [guid, e] : endpoints_) {
    if (e.local && !include_local) continue;
    TopicInfo& t = topics[e.topic];
    t.name = e.topic;
    t.type_names.insert(e.type_name);
    (e.kind == EndpointKind::kWriter ? t.writers : t.readers).push_back(e);
  }
  std::vector<TopicInfo> out;
  out.reserve(topics.size());
  for (auto& [name, t] : topics) out.push_back(std::move(t));
  return out;
}

std::vector<TopicInfo> DomainGraph::snapshot(bool include_local) const {
  std::lock_guard lock(mutex_);
  return snapshot_locked(include_local);
}

std::optional<TopicInfo> DomainGraph::topic(const std::string& name, bool include_local) const {
  for (auto& t : snapshot(include_local)) {
    if (t.name == name) return t;
  }
  return std::nullopt;
}

std::vector<ParticipantInfo> DomainGraph::participants() const {
  std::lock_guard lock(mutex_);
  std::vector<ParticipantInfo> out;
  for (const auto& [prefix, name] : participant_names_) out.push_back({prefix, name});
  return out;
}

bool DomainGraph::wait_for_topics(std::chrono::milliseconds timeout) const {
  std::unique_lock lock(mutex_);
  return changed_.wait_for(lock, timeout, [&] { return !snapshot_locked(false).empty(); });
}

bool DomainGraph::wait_for_writer(const std::string& topic,
                                  std::chrono::milliseconds timeout) const {
  std::unique_lock lock(mutex_);
  return changed_.wait_for(lock, timeout, [&] {
    return std::any_of(endpoints_.begin(), endpoints_.end(), [&](const auto& kv) {
      return !kv.second.local && kv.second.kind == EndpointKind::kWriter &&
             kv.second.topic == topic;
    });
  });
}

void DomainGraph::wait_until_settled(std::chrono::milliseconds quiet,
                                     std::chrono::milliseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::unique_lock lock(mutex_);
  while (true) {
    const auto now = std::chrono::steady_clock::now();
    const auto settle_at = last_change_ + quiet;
    if (now >= settle_at || now >= deadline) return;
    changed_.wait_until(lock, std::min(settle_at, deadline));
  }
}

}  // namespace bcnav::tools::introspect
