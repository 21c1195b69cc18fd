// A reader of any topic as raw serialized samples (RawPubSubType), with a QoS chosen to match
// the writers discovery reported (matching_reader_qos), delivering every sample with its
// timestamps, writer GUID and sequence number on the middleware's listener thread, and
// counting samples lost and rejected.
#pragma once

#include <atomic>
#include <cstdint>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <functional>
#include <span>
#include <string>

#include "tools/introspect/graph.hpp"
#include "tools/introspect/raw_type.hpp"

namespace bcnav::tools::introspect {

struct RawSample {
  std::span<const std::uint8_t> cdr;  // encapsulation header + body; valid during the call only
  rtps::Time_t source_timestamp;      // the writer's clock
  rtps::Time_t reception_timestamp;   // this process's clock when the sample arrived
  rtps::GUID_t writer;
  rtps::SequenceNumber_t sequence;  // RTPS sequence number of the writer
};

struct RawReaderOptions {
  // Keep-last depth at least this (and at least every writer's announced depth): a reader
  // whose callback runs late must not drop samples the writer offered.
  std::int32_t min_depth = 32;
  std::uint32_t max_sample_bytes = 16u << 20;  // payload pool hint for RawPubSubType
};

// A QoS that matches every writer of `topic`: best effort if any writer is best effort,
// volatile if any writer is volatile, the writers' ownership kind, the union of their
// partitions and data representations, keep-last with a depth >= theirs, no data-sharing.
dds::DataReaderQos matching_reader_qos(const TopicInfo& topic,
                                       const RawReaderOptions& options = {});
// The subscriber QoS (partition is a subscriber policy): the union of the writers' partitions.
dds::SubscriberQos matching_subscriber_qos(const TopicInfo& topic);

class RawReader : private dds::DataReaderListener {
 public:
  using Callback = std::function<void(const RawSample&)>;

  // Creates (or reuses) the topic on `participant` with a RawPubSubType registered under the
  // discovered type name, and a reader with matching_reader_qos(topic). Throws
  // std::runtime_error naming the topic when the type, topic or reader cannot be created (for
  // example when the participant already registered another type under that name).
  RawReader(dds::DomainParticipant& participant, const TopicInfo& topic, Callback on_sample,
            const RawReaderOptions& options = {});
  ~RawReader() override;
  RawReader(const RawReader&) = delete;
  RawReader& operator=(const RawReader&) = delete;

  std::uint64_t received() const { return received_.load(); }
  std::uint64_t lost() const { return lost_.load(); }          // on_sample_lost total
  std::uint64_t rejected() const { return rejected_.load(); }  // on_sample_rejected total
  int matched_writers() const { return matched_.load(); }
  int incompatible_qos() const { return incompatible_.load(); }
  const std::string& topic_name() const { return topic_name_; }
  const std::string& type_name() const { return type_name_; }
  dds::DataReader& raw() { return *reader_; }

 private:
  void on_data_available(dds::DataReader* reader) override;
  void on_sample_lost(dds::DataReader*, const dds::SampleLostStatus& s) override;
  void on_sample_rejected(dds::DataReader*, const dds::SampleRejectedStatus& s) override;
  void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& s) override;
  void on_requested_incompatible_qos(dds::DataReader*,
                                     const dds::RequestedIncompatibleQosStatus& s) override;

  dds::DomainParticipant& participant_;
  std::string topic_name_;
  std::string type_name_;
  Callback on_sample_;
  dds::Subscriber* subscriber_ = nullptr;
  dds::DataReader* reader_ = nullptr;
  RawData buffer_;  // reused: take_next_sample deserializes into it
  std::atomic<std::uint64_t> received_{0};
  std::atomic<std::uint64_t> lost_{0};
  std::atomic<std::uint64_t> rejected_{0};
  std::atomic<int> matched_{0};
  std::atomic<int> incompatible_{0};
};

}  // namespace bcnav::tools::introspect
