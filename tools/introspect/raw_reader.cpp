// RawReader and the QoS that matches discovered writers (see raw_reader.hpp).
#include "tools/introspect/raw_reader.hpp"

#include <algorithm>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <set>
#include <stdexcept>

namespace bcnav::tools::introspect {

using eprosima::fastrtps::types::ReturnCode_t;

dds::DataReaderQos matching_reader_qos(const TopicInfo& topic, const RawReaderOptions& options) {
  dds::DataReaderQos qos = dds::DATAREADER_QOS_DEFAULT;
  bool all_reliable = !topic.writers.empty();
  bool all_transient = !topic.writers.empty();
  bool exclusive = false;
  std::int32_t depth = options.min_depth;
  std::set<dds::DataRepresentationId_t> representations;
  for (const auto& w : topic.writers) {
    all_reliable = all_reliable && w.qos.reliability == dds::RELIABLE_RELIABILITY_QOS;
    all_transient = all_transient && w.qos.durability != dds::VOLATILE_DURABILITY_QOS;
    exclusive = exclusive || w.qos.ownership == dds::EXCLUSIVE_OWNERSHIP_QOS;
    if (w.qos.history_announced && w.qos.history == dds::KEEP_LAST_HISTORY_QOS) {
      depth = std::max(depth, w.qos.depth);
    }
    representations.insert(w.qos.representations.begin(), w.qos.representations.end());
  }
  // A reliable reader never matches a best-effort writer, a transient-local one never a
  // volatile writer: request the weakest any writer offers.
  qos.reliability().kind =
      all_reliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind =
      all_transient ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
  qos.ownership().kind = exclusive ? dds::EXCLUSIVE_OWNERSHIP_QOS : dds::SHARED_OWNERSHIP_QOS;
  qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = depth;
  qos.resource_limits().max_samples_per_instance = depth;
  qos.resource_limits().max_samples = std::max(depth * 4, 5000);
  // Samples of any size: payloads are allocated as they arrive and reused.
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  qos.data_sharing().off();
  if (!representations.empty()) {
    representations.insert(dds::XCDR_DATA_REPRESENTATION);
    qos.type_consistency().representation.m_value.assign(representations.begin(),
                                                         representations.end());
  }
  return qos;
}

dds::SubscriberQos matching_subscriber_qos(const TopicInfo& topic) {
  dds::SubscriberQos qos = dds::SUBSCRIBER_QOS_DEFAULT;
  std::set<std::string> partitions;
  bool default_partition = false;
  for (const auto& w : topic.writers) {
    if (w.qos.partitions.empty()) default_partition = true;
    partitions.insert(w.qos.partitions.begin(), w.qos.partitions.end());
  }
  // Partition is a subscriber policy: one subscriber per raw reader, in every writer's partition.
  if (!partitions.empty()) {
    if (default_partition) qos.partition().push_back("");
    for (const auto& p : partitions) qos.partition().push_back(p.c_str());
  }
  return qos;
}

RawReader::RawReader(dds::DomainParticipant& participant, const TopicInfo& topic,
                     Callback on_sample, const RawReaderOptions& options)
    : participant_(participant), topic_name_(topic.name), on_sample_(std::move(on_sample)) {
  if (topic.type_names.empty()) {
    throw std::runtime_error("raw reader for topic '" + topic.name + "': no type name discovered");
  }
  type_name_ = *topic.type_names.begin();
  const bool keyed = std::any_of(topic.writers.begin(), topic.writers.end(),
                                 [](const EndpointInfo& w) { return w.keyed; });
  dds::Topic* t = dynamic_cast<dds::Topic*>(participant_.lookup_topicdescription(topic_name_));
  if (t == nullptr) {
    dds::TypeSupport existing = participant_.find_type(type_name_);
    if (existing.empty()) {
      dds::TypeSupport type(new RawPubSubType(type_name_, keyed, options.max_sample_bytes));
      if (type.register_type(&participant_, type_name_) != ReturnCode_t::RETCODE_OK) {
        throw std::runtime_error("raw reader for topic '" + topic_name_ +
                                 "': cannot register raw type '" + type_name_ + "'");
      }
    } else if (dynamic_cast<RawPubSubType*>(existing.get()) == nullptr) {
      throw std::runtime_error("raw reader for topic '" + topic_name_ + "': type '" + type_name_ +
                               "' is already registered on this participant with a non-raw type");
    }
    t = participant_.create_topic(topic_name_, type_name_, dds::TOPIC_QOS_DEFAULT);
    if (t == nullptr) {
      throw std::runtime_error("raw reader: cannot create topic '" + topic_name_ + "'");
    }
  }
  subscriber_ = participant_.create_subscriber(matching_subscriber_qos(topic));
  if (subscriber_ == nullptr) throw std::runtime_error("raw reader: cannot create subscriber");
  dds::StatusMask mask = dds::StatusMask::data_available();
  mask << dds::StatusMask::sample_lost() << dds::StatusMask::sample_rejected()
       << dds::StatusMask::subscription_matched() << dds::StatusMask::requested_incompatible_qos();
  reader_ = subscriber_->create_datareader(t, matching_reader_qos(topic, options), this, mask);
  if (reader_ == nullptr) {
    participant_.delete_subscriber(subscriber_);
    throw std::runtime_error("raw reader: cannot create reader on topic '" + topic_name_ + "'");
  }
}

RawReader::~RawReader() {
  reader_->set_listener(nullptr);
  subscriber_->delete_datareader(reader_);
  participant_.delete_subscriber(subscriber_);
  // The topic stays: other raw readers may use it; the participant deletes it at the end.
}

void RawReader::on_data_available(dds::DataReader* reader) {
  dds::SampleInfo info;
  while (reader->take_next_sample(&buffer_, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    received_.fetch_add(1, std::memory_order_relaxed);
    RawSample s{std::span<const std::uint8_t>(buffer_.bytes), info.source_timestamp,
                info.reception_timestamp, info.sample_identity.writer_guid(),
                info.sample_identity.sequence_number()};
    if (on_sample_) on_sample_(s);
  }
}

void RawReader::on_sample_lost(dds::DataReader*, const dds::SampleLostStatus& s) {
  lost_.store(static_cast<std::uint64_t>(s.total_count));
}

void RawReader::on_sample_rejected(dds::DataReader*, const dds::SampleRejectedStatus& s) {
  rejected_.store(s.total_count);
}

void RawReader::on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& s) {
  matched_.store(s.current_count);
}

void RawReader::on_requested_incompatible_qos(dds::DataReader*,
                                              const dds::RequestedIncompatibleQosStatus& s) {
  incompatible_.store(s.total_count);
}

}  // namespace bcnav::tools::introspect
