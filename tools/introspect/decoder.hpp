// Decoder: CDR bytes (encapsulation header included, as RawReader delivers them) to XTypes
// DynamicData of a resolved DynamicType, through Fast DDS's DynamicPubSubType.
#pragma once

#include <fastrtps/types/DynamicDataPtr.h>
#include <fastrtps/types/DynamicPubSubType.h>
#include <fastrtps/types/DynamicTypePtr.h>

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>

namespace bcnav::tools::introspect {

class DecodeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Decoder {
 public:
  explicit Decoder(eprosima::fastrtps::types::DynamicType_ptr type);
  // Throws DecodeError naming the type and the sample size when the bytes do not parse.
  eprosima::fastrtps::types::DynamicData_ptr decode(std::span<const std::uint8_t> cdr);
  const eprosima::fastrtps::types::DynamicType_ptr& type() const { return type_; }

 private:
  eprosima::fastrtps::types::DynamicType_ptr type_;
  eprosima::fastrtps::types::DynamicPubSubType pubsub_;
};

}  // namespace bcnav::tools::introspect
