// Recorded CDR bytes -> a generated wire type, through the type's own PubSubType (the same code
// the middleware runs on receive), with the checks a file from outside needs: the encapsulation
// header is there, the length fits the type's maximum, and the bytes are enough for the sample.
#pragma once

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdint>
#include <span>
#include <string>

#include "hal/replay/message_source.hpp"

namespace bcnav::hal::replay {

// Decodes `m` into `out`; throws ReplayError naming the source, topic, message index and what
// is wrong. PubSubType is e.g. msg::LaserScanPubSubType (one instance per decoder, reused).
template <class PubSubType>
void decode_cdr(PubSubType& type, const std::string& source, const RecordedMessage& m,
                typename PubSubType::type& out) {
  auto fail = [&](const std::string& what) {
    throw ReplayError("recording " + source + ": topic " + std::string(m.topic) + " message #" +
                      std::to_string(m.index) + " (log time " + std::to_string(m.log_time_ns) +
                      " ns, " + std::to_string(m.cdr.size()) + " bytes): " + what);
  };
  if (m.cdr.size() < 4) fail("shorter than the 4-byte CDR encapsulation header");
  if (type.m_typeSize != 0 && m.cdr.size() > type.m_typeSize) {
    fail("longer than the largest " + std::string(type.getName()) + " (" +
         std::to_string(type.m_typeSize) + " bytes)");
  }
  // A payload that borrows the recorded bytes (no copy); it must not free them, so its pointer
  // is taken back before it is destroyed, whatever happens in between.
  struct Borrowed {
    eprosima::fastrtps::rtps::SerializedPayload_t payload;
    ~Borrowed() { payload.data = nullptr; }
  } b;
  b.payload.data = const_cast<std::uint8_t*>(m.cdr.data());
  b.payload.length = static_cast<std::uint32_t>(m.cdr.size());
  b.payload.max_size = b.payload.length;
  bool ok = false;
  try {
    ok = type.deserialize(&b.payload, &out);
  } catch (const eprosima::fastcdr::exception::Exception& e) {
    fail(std::string("not a valid ") + type.getName() + ": " + e.what());
  }
  if (!ok) fail(std::string("truncated: too few bytes for a ") + type.getName());
}

}  // namespace bcnav::hal::replay
