// RawPubSubType: serialized bytes in, the same bytes out (see raw_type.hpp).
#include "tools/introspect/raw_type.hpp"

#include <cstring>

namespace bcnav::tools::introspect {

namespace rtps = eprosima::fastrtps::rtps;

RawPubSubType::RawPubSubType(const std::string& type_name, bool keyed, std::uint32_t max_bytes) {
  setName(type_name.c_str());
  m_typeSize = max_bytes;
  m_isGetKeyDefined = keyed;
  // Not plain and not bounded: data-sharing and loans are off for this type, so a
  // data-sharing writer (the camera) falls back to a transport (SHM or UDP) for this reader.
}

bool RawPubSubType::serialize(void* data, rtps::SerializedPayload_t* payload) {
  const auto& raw = *static_cast<RawData*>(data);
  if (raw.bytes.size() > payload->max_size) return false;
  std::memcpy(payload->data, raw.bytes.data(), raw.bytes.size());
  payload->length = static_cast<std::uint32_t>(raw.bytes.size());
  if (raw.bytes.size() >= 2) payload->encapsulation = raw.bytes[1];
  return true;
}

bool RawPubSubType::deserialize(rtps::SerializedPayload_t* payload, void* data) {
  auto& raw = *static_cast<RawData*>(data);
  raw.bytes.assign(payload->data, payload->data + payload->length);  // reuses capacity
  return true;
}

std::function<std::uint32_t()> RawPubSubType::getSerializedSizeProvider(void* data) {
  return [data] { return static_cast<std::uint32_t>(static_cast<RawData*>(data)->bytes.size()); };
}

void* RawPubSubType::createData() {
  return new RawData();
}

void RawPubSubType::deleteData(void* data) {
  delete static_cast<RawData*>(data);
}

bool RawPubSubType::getKey(void*, rtps::InstanceHandle_t* ihandle, bool) {
  if (!m_isGetKeyDefined) return false;
  *ihandle = rtps::InstanceHandle_t();
  ihandle->value[0] = 1;  // one fixed, non-nil instance
  return true;
}

}  // namespace bcnav::tools::introspect
