// The recorder: follows the DDS graph of a domain, subscribes to every topic (or the chosen
// ones) as raw CDR the moment a writer appears, gives each an MCAP channel whose schema is the
// type's OMG IDL, and hands every sample to the write queue with its receive and source time.
//
// Types come from the TypeResolver (TypeLookup first, bcnav's generated types only as a
// fallback); a topic whose type resolves nowhere is still recorded, without a schema, and says
// so. Loss is counted three ways: the middleware's sample-lost status, gaps in each writer's
// RTPS sequence numbers, and samples the write queue had to drop.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "idl/mcap/mcap.hpp"
#include "tools/introspect/participant.hpp"
#include "tools/introspect/raw_reader.hpp"
#include "tools/introspect/type_resolver.hpp"
#include "tools/record/write_queue.hpp"

namespace bcnav::tools::record {

struct RecorderOptions {
  std::set<std::string> topics;   // empty: every topic discovered
  std::set<std::string> exclude;  // never recorded
  std::chrono::milliseconds type_timeout{3000};
};

struct TopicReport {
  std::string topic;
  std::string type_name;
  std::string schema_source;  // "typelookup", "discovery", "generated", "none"
  std::uint64_t messages = 0;
  std::uint64_t bytes = 0;
  std::uint64_t lost_middleware = 0;  // sample-lost status of the reader
  std::uint64_t lost_gaps = 0;        // missing RTPS sequence numbers
  std::uint64_t dropped = 0;          // the write queue was full
};

class Recorder {
 public:
  Recorder(introspect::IntrospectionParticipant& participant, mcap::Writer& writer,
           WriteQueue& queue, RecorderOptions options);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // Subscribes to topics that appeared since the last call, at once (raw, no type needed), so
  // nothing published while their types are being resolved is missed: those samples wait in
  // the stream and are queued as soon as the topic has its channel. Types are resolved in
  // parallel. Returns the topics that are now being recorded (each once): channel open and a
  // writer matched, so what it publishes from now on reaches the file. A topic whose writers
  // never match (a QoS it cannot follow) is never returned. Messages about topics (a type that
  // did not resolve, a failed reader) go to `notes`.
  std::vector<std::string> poll(std::vector<std::string>& notes);
  // Deletes the readers: no sample arrives after this returns.
  void unsubscribe();

  std::vector<TopicReport> report() const;
  std::size_t subscribed() const;

 private:
  struct Stream;  // one recorded topic
  void on_sample(Stream& s, const introspect::RawSample& sample);
  // `resolved`: the stream's type as resolve() found it (nullopt: it resolved nowhere).
  void open_channel(Stream& s, const introspect::TopicInfo& t,
                    const std::optional<introspect::ResolvedType>& resolved,
                    std::vector<std::string>& notes);

  introspect::IntrospectionParticipant& participant_;
  mcap::Writer& writer_;
  WriteQueue& queue_;
  RecorderOptions options_;
  mutable std::mutex mutex_;
  std::map<std::string, std::unique_ptr<Stream>> streams_;  // by topic
  std::set<std::string> refused_;                           // could not subscribe: not retried
};

}  // namespace bcnav::tools::record
