// A generated wire type serialized exactly as it travels and as bcnav-record stores it
// (PubSubType::serialize, the 4-byte encapsulation header included): what tests put in
// synthetic recordings.
#pragma once

#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdint>
#include <stdexcept>
#include <vector>

namespace bcnav::test {

template <class PubSubType>
std::vector<std::uint8_t> to_cdr(const typename PubSubType::type& sample) {
  PubSubType type;
  typename PubSubType::type copy = sample;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&copy)());
  if (!type.serialize(&copy, &payload)) throw std::runtime_error("serialize failed");
  return {payload.data, payload.data + payload.length};
}

}  // namespace bcnav::test
