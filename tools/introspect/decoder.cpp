// Decoder (see decoder.hpp).
#include "tools/introspect/decoder.hpp"

#include <fastrtps/types/DynamicData.h>
#include <fastrtps/types/DynamicDataFactory.h>
#include <fastrtps/types/DynamicType.h>

namespace bcnav::tools::introspect {

namespace xt = eprosima::fastrtps::types;

Decoder::Decoder(xt::DynamicType_ptr type) : type_(std::move(type)), pubsub_(type_) {
  if (!type_) throw DecodeError("decoder: null type");
}

xt::DynamicData_ptr Decoder::decode(std::span<const std::uint8_t> cdr) {
  const std::string where =
      "decode " + type_->get_name() + " from " + std::to_string(cdr.size()) + " bytes";
  if (cdr.size() < 4) throw DecodeError(where + ": shorter than the encapsulation header");
  if (cdr[0] != 0 || cdr[1] > 3) {
    throw DecodeError(where + ": unsupported encapsulation 0x" + std::to_string(cdr[0]) + "," +
                      std::to_string(cdr[1]) + " (XCDR1 CDR_BE/CDR_LE/PL_CDR expected)");
  }
  xt::DynamicData_ptr data(xt::DynamicDataFactory::get_instance()->create_data(type_));
  // SerializedPayload_t owns its buffer; point it at the caller's bytes for the call only.
  eprosima::fastrtps::rtps::SerializedPayload_t payload;
  payload.data = const_cast<eprosima::fastrtps::rtps::octet*>(cdr.data());
  payload.length = static_cast<std::uint32_t>(cdr.size());
  payload.max_size = payload.length;
  bool ok = false;
  try {
    ok = pubsub_.deserialize(&payload, data.get());
  } catch (const std::exception& e) {
    payload.data = nullptr;
    throw DecodeError(where + ": " + e.what());
  }
  payload.data = nullptr;
  if (!ok) throw DecodeError(where + ": the bytes do not match the type");
  return data;
}

}  // namespace bcnav::tools::introspect
