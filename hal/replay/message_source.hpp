// Where recorded messages come from: an MCAP file (mcap_source.hpp) or memory (tests). A source
// pushes every message, in recorded order, to a callback: the MCAP reader is push-shaped
// (mcap::Reader::read), and a pull interface over it would need either a second thread or the
// whole file in memory. The callback may block (the replay board waits there for the
// controller's answer), which is what makes streaming replay of long recordings possible.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace bcnav::hal::replay {

// A recording that cannot be replayed as asked: the message names the file, the topic and the
// message index (or byte offset) where the problem is.
class ReplayError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RecordedMessage {
  std::string_view topic;             // the DDS topic name, e.g. "bcnav/scan"
  std::string_view type_name;         // the IDL type (schema name), "" when the source has none
  std::uint64_t index = 0;            // position in the recording, from 0
  std::uint64_t log_time_ns = 0;      // when the recorder received it
  std::uint64_t publish_time_ns = 0;  // the writer's source timestamp
  std::span<const std::uint8_t> cdr;  // serialized sample incl. the encapsulation header; valid
                                      // only during the callback
};

struct SourceDamage {
  std::uint64_t offset = 0;
  std::string what;
};

class MessageSource {
 public:
  virtual ~MessageSource() = default;
  // The file path, or a name for an in-memory recording: every error message starts with it.
  virtual const std::string& name() const = 0;
  // Delivers every readable message in order until the callback returns false. Throws
  // ReplayError when the source cannot be read at all.
  virtual void read(const std::function<bool(const RecordedMessage&)>& on_message) = 0;
  // Damage found so far (all of it once read() returned).
  virtual std::vector<SourceDamage> damage() const = 0;
};

// A recording built in memory: messages appended one by one, read back in that order.
class MemorySource final : public MessageSource {
 public:
  explicit MemorySource(std::string name = "memory") : name_(std::move(name)) {}

  void add(std::string topic, std::string type_name, std::uint64_t log_time_ns,
           std::uint64_t publish_time_ns, std::vector<std::uint8_t> cdr);
  // Damage to report, as a file reader would (for tests of the error paths).
  void add_damage(SourceDamage d) { damage_.push_back(std::move(d)); }
  std::size_t size() const { return messages_.size(); }

  const std::string& name() const override { return name_; }
  void read(const std::function<bool(const RecordedMessage&)>& on_message) override;
  std::vector<SourceDamage> damage() const override { return damage_; }

 private:
  struct Stored {
    std::string topic;
    std::string type_name;
    std::uint64_t log_time_ns;
    std::uint64_t publish_time_ns;
    std::vector<std::uint8_t> cdr;
  };
  std::string name_;
  std::vector<Stored> messages_;
  std::vector<SourceDamage> damage_;
};

}  // namespace bcnav::hal::replay
