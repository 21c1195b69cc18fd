#include "hal/replay/message_source.hpp"

namespace bcnav::hal::replay {

void MemorySource::add(std::string topic, std::string type_name, std::uint64_t log_time_ns,
                       std::uint64_t publish_time_ns, std::vector<std::uint8_t> cdr) {
  messages_.push_back(
      Stored{std::move(topic), std::move(type_name), log_time_ns, publish_time_ns, std::move(cdr)});
}

void MemorySource::read(const std::function<bool(const RecordedMessage&)>& on_message) {
  for (std::size_t i = 0; i < messages_.size(); ++i) {
    const Stored& s = messages_[i];
    const RecordedMessage m{s.topic, s.type_name, i, s.log_time_ns, s.publish_time_ns, s.cdr};
    if (!on_message(m)) return;
  }
}

}  // namespace bcnav::hal::replay
