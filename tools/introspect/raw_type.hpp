// A TopicDataType that carries a sample's serialized bytes untouched, the 4-byte encapsulation
// header included, so a reader can receive any topic without its generated type. It is
// registered under the discovered type name: Fast DDS 2.9 matches a reader without
// TypeInformation against a writer with one by type name (EDP falls back to the name when
// either side has no type identity), which the integration test checks against bcnav-sim.
#pragma once

#include <cstdint>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <string>
#include <vector>

namespace bcnav::tools::introspect {

// The sample of RawPubSubType: the serialized payload exactly as it arrived.
struct RawData {
  std::vector<std::uint8_t> bytes;
};

class RawPubSubType : public eprosima::fastdds::dds::TopicDataType {
 public:
  // `keyed` must equal the writers' topic kind: Fast DDS never matches WITH_KEY against NO_KEY.
  // `max_bytes` bounds one sample (a hint for the payload pool, checked on serialize).
  RawPubSubType(const std::string& type_name, bool keyed, std::uint32_t max_bytes);

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override;
  void deleteData(void* data) override;
  // Keyed topics: the raw bytes do not say where the key is, so every sample maps to one
  // instance unless the writer sent a key hash inline (which Fast DDS then uses instead).
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* ihandle,
              bool force_md5) override;
};

}  // namespace bcnav::tools::introspect
