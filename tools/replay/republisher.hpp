// The DDS side of bcnav-replay: one project writer (wire::Writer, kTopics QoS, so the camera
// still goes through data-sharing) per topic, fed with recorded CDR decoded into the generated
// type. Writers stamp header.seq themselves, as every bcnav publisher does.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "hal/replay/message_source.hpp"
#include "idl/wire/participant.hpp"

namespace bcnav::tools::replay {

class TopicRepublisher {
 public:
  virtual ~TopicRepublisher() = default;
  // Decodes `m` into the sample to publish next (throws bcnav::hal::replay::ReplayError naming
  // source, topic and index) and returns its header stamp, for a replay paced by stamps.
  virtual std::int64_t decode(const std::string& source,
                              const bcnav::hal::replay::RecordedMessage& m) = 0;
  // Publishes the last decoded sample; false when the middleware refused it.
  virtual bool publish() = 0;
  virtual const wire::MatchCounter& matches() const = 0;
  // Waits until every matched reliable reader acknowledged what was published, so nothing in
  // flight is lost when the program exits; false on timeout.
  virtual bool flush(std::chrono::milliseconds timeout) = 0;
};

// Makes the writer for `topic`; nullptr for a name outside the topic table.
std::unique_ptr<TopicRepublisher> make_republisher(wire::Participant& participant,
                                                   wire::TopicId topic);

// "scan", "bcnav/scan" -> TopicId; nullopt for anything else.
std::optional<wire::TopicId> parse_topic(std::string_view name);

}  // namespace bcnav::tools::replay
