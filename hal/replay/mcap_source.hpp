// A recording on disk: the messages of an MCAP file written by bcnav-record (one channel per
// DDS topic, message encoding "cdr", schema name = the IDL type).
#pragma once

#include <memory>
#include <string>

#include "hal/replay/message_source.hpp"

namespace bcnav::mcap {
class Reader;
}

namespace bcnav::hal::replay {

class McapSource final : public MessageSource {
 public:
  // Opens the file; throws ReplayError naming it when it is missing or not MCAP.
  explicit McapSource(std::string path);
  ~McapSource() override;

  const std::string& name() const override { return path_; }
  // Throws ReplayError on a channel whose message encoding is not "cdr".
  void read(const std::function<bool(const RecordedMessage&)>& on_message) override;
  std::vector<SourceDamage> damage() const override;

 private:
  std::string path_;
  std::unique_ptr<mcap::Reader> reader_;
};

}  // namespace bcnav::hal::replay
