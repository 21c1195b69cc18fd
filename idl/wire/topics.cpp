#include "idl/wire/topics.hpp"

#include <stdexcept>

namespace bcnav::wire {

namespace dds = eprosima::fastdds::dds;

const TopicSpec& spec(TopicId id) {
  for (const auto& t : kTopics) {
    if (t.id == id) return t;
  }
  throw std::logic_error("bcnav::wire::spec: topic id missing from kTopics");
}

std::optional<TopicId> find_topic(std::string_view name) {
  for (const auto& t : kTopics) {
    if (t.name == name) return t.id;
  }
  return std::nullopt;
}

namespace {

template <class Qos>
void apply_common(Qos& qos, const TopicSpec& topic) {
  qos.reliability().kind =
      topic.reliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind =
      topic.transient_local ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = topic.depth;
  // Bounded resources: every sample slot is allocated when the endpoint is created.
  qos.resource_limits().max_samples = topic.depth;
  qos.resource_limits().max_instances = 1;
  qos.resource_limits().max_samples_per_instance = topic.depth;
  if (topic.data_sharing) {
    qos.data_sharing().automatic();
  } else {
    qos.data_sharing().off();
  }
}

}  // namespace

dds::DataWriterQos writer_qos(const TopicSpec& topic) {
  dds::DataWriterQos qos = dds::DATAWRITER_QOS_DEFAULT;
  apply_common(qos, topic);
  // Preallocated history; the writer never grows its pool after creation.
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_MEMORY_MODE;
  qos.publish_mode().kind = dds::SYNCHRONOUS_PUBLISH_MODE;
  if (topic.reliable) {
    // A reliable writer that cannot deliver blocks at most this long before failing the write.
    qos.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(0, 100'000'000);
  }
  return qos;
}

dds::DataReaderQos reader_qos(const TopicSpec& topic) {
  dds::DataReaderQos qos = dds::DATAREADER_QOS_DEFAULT;
  apply_common(qos, topic);
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_MEMORY_MODE;
  return qos;
}

}  // namespace bcnav::wire
