// The type support every bcnav reader and writer registers: the generated PubSubType, except
// that a received payload Fast CDR cannot decode is refused instead of ending the process.
// The generated deserialize() catches only NotEnoughMemoryException; a payload with a bad
// encapsulation header (found by tests/fuzz/dds_samples_fuzz.cpp: two bytes, 0x0a 0x8a) throws
// BadParamException through the middleware's receive thread, so any participant on the domain
// could stop the controller or the simulation with one sample. Refused, the sample is dropped
// by the middleware like any other it cannot deserialize.
#pragma once

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

namespace bcnav::wire {

template <class PubSubType>
class GuardedType final : public PubSubType {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return PubSubType::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    }
  }
};

}  // namespace bcnav::wire
