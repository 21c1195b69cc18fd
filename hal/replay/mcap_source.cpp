#include "hal/replay/mcap_source.hpp"

#include "idl/mcap/mcap.hpp"

namespace bcnav::hal::replay {

McapSource::McapSource(std::string path) : path_(std::move(path)) {
  try {
    reader_ = std::make_unique<mcap::Reader>(path_);
  } catch (const mcap::Error& e) {
    throw ReplayError("recording " + path_ + ": " + e.what());
  }
}

McapSource::~McapSource() = default;

void McapSource::read(const std::function<bool(const RecordedMessage&)>& on_message) {
  std::uint64_t index = 0;
  reader_->read([&](const mcap::MessageView& v) {
    const mcap::Channel* channel = reader_->channel(v.channel_id);
    if (channel == nullptr) {
      throw ReplayError("recording " + path_ + ": message #" + std::to_string(index) +
                        " is on channel " + std::to_string(v.channel_id) +
                        ", which the file never declares");
    }
    if (channel->message_encoding != "cdr") {
      throw ReplayError("recording " + path_ + ": topic " + channel->topic +
                        " has message encoding '" + channel->message_encoding +
                        "', replay needs 'cdr'");
    }
    const mcap::Schema* schema = reader_->schema(channel->schema_id);
    const RecordedMessage m{
        channel->topic,    schema != nullptr ? std::string_view(schema->name) : std::string_view(),
        index++,           v.log_time_ns,
        v.publish_time_ns, v.data};
    return on_message(m);
  });
}

std::vector<SourceDamage> McapSource::damage() const {
  std::vector<SourceDamage> out;
  for (const mcap::Damage& d : reader_->damage()) out.push_back({d.offset, d.what});
  return out;
}

}  // namespace bcnav::hal::replay
