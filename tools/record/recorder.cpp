#include "tools/record/recorder.hpp"

#include <atomic>
#include <exception>
#include <future>
#include <optional>

#include "idl/wire/schema_text.hpp"
#include "tools/introspect/idl_writer.hpp"

namespace bcnav::tools::record {

namespace {

std::uint64_t to_ns(const introspect::rtps::Time_t& t) {
  const std::int64_t ns = static_cast<std::int64_t>(t.seconds()) * 1'000'000'000 + t.nanosec();
  return ns > 0 ? static_cast<std::uint64_t>(ns) : 0;
}

struct Pending {
  std::uint32_t sequence;
  std::uint64_t log_time_ns;
  std::uint64_t publish_time_ns;
  std::vector<std::uint8_t> data;
};

}  // namespace

struct Recorder::Stream {
  std::string topic;
  std::string type_name;
  std::string schema_source = "none";
  std::unique_ptr<introspect::RawReader> reader;

  // Until the channel exists, samples wait here (the listener thread and poll() share it).
  std::mutex mutex;
  std::optional<std::uint16_t> channel;
  std::vector<Pending> pending;

  std::atomic<std::uint64_t> messages{0};
  std::atomic<std::uint64_t> bytes{0};
  std::atomic<std::uint64_t> gaps{0};
  std::atomic<std::uint64_t> dropped{0};
  bool announced = false;        // poll() has returned it: it has its channel and a matched writer
  std::uint64_t lost_final = 0;  // the reader's sample-lost count when it was deleted
  std::map<introspect::rtps::GUID_t, std::int64_t> last_seq;  // listener thread only

  void queue(WriteQueue& q, std::uint16_t ch, std::uint32_t seq, std::uint64_t log_ns,
             std::uint64_t pub_ns, std::span<const std::uint8_t> data) {
    if (q.push(ch, seq, log_ns, pub_ns, data)) {
      messages.fetch_add(1, std::memory_order_relaxed);
      bytes.fetch_add(data.size(), std::memory_order_relaxed);
    } else {
      dropped.fetch_add(1, std::memory_order_relaxed);
    }
  }
};

Recorder::Recorder(introspect::IntrospectionParticipant& participant, mcap::Writer& writer,
                   WriteQueue& queue, RecorderOptions options)
    : participant_(participant), writer_(writer), queue_(queue), options_(std::move(options)) {}

Recorder::~Recorder() {
  unsubscribe();
}

std::vector<std::string> Recorder::poll(std::vector<std::string>& notes) {
  // 1. Subscribe to every new topic now.
  std::vector<std::pair<Stream*, introspect::TopicInfo>> fresh;
  for (const introspect::TopicInfo& t : participant_.graph().snapshot()) {
    if (t.writers.empty() || t.type_names.empty()) continue;
    if (!options_.topics.empty() && options_.topics.count(t.name) == 0) continue;
    if (options_.exclude.count(t.name) != 0) continue;
    {
      std::lock_guard lock(mutex_);
      if (streams_.count(t.name) != 0 || refused_.count(t.name) != 0) continue;
    }
    auto s = std::make_unique<Stream>();
    s->topic = t.name;
    s->type_name = *t.type_names.begin();
    if (t.type_names.size() > 1) {
      notes.push_back(t.name + ": writers disagree on the type (" +
                      std::to_string(t.type_names.size()) + " names); recording as " +
                      s->type_name);
    }
    Stream* raw = s.get();
    try {
      s->reader = std::make_unique<introspect::RawReader>(
          participant_.readers(), t,
          [this, raw](const introspect::RawSample& sample) { on_sample(*raw, sample); });
    } catch (const std::exception& e) {
      notes.push_back(t.name + ": cannot subscribe: " + e.what());
      std::lock_guard lock(mutex_);
      refused_.insert(t.name);
      continue;
    }
    std::lock_guard lock(mutex_);
    fresh.emplace_back(raw, t);
    streams_.emplace(t.name, std::move(s));
  }

  // 2. Resolve their types side by side (each may wait for TypeLookup up to the timeout), then
  // give each its schema and channel and release what it received meanwhile.
  std::vector<std::future<std::optional<introspect::ResolvedType>>> resolving;
  for (auto& [s, t] : fresh) {
    resolving.push_back(std::async(std::launch::async, [this, type = s->type_name] {
      return participant_.types().resolve(type, options_.type_timeout);
    }));
  }
  for (std::size_t i = 0; i < fresh.size(); ++i) {
    auto& [s, t] = fresh[i];
    open_channel(*s, t, resolving[i].get(), notes);
  }

  // 3. A topic is being recorded once its reader has matched a writer: from then on what that
  // writer publishes reaches the file (on a secure domain the match may come well after the
  // topic was discovered).
  std::vector<std::string> recording;
  std::lock_guard lock(mutex_);
  for (auto& [name, s] : streams_) {
    if (s->announced || !s->reader || s->reader->matched_writers() == 0) continue;
    std::lock_guard stream_lock(s->mutex);
    if (!s->channel) continue;
    s->announced = true;
    recording.push_back(name);
  }
  return recording;
}

void Recorder::open_channel(Stream& s, const introspect::TopicInfo& t,
                            const std::optional<introspect::ResolvedType>& resolved,
                            std::vector<std::string>& notes) {
  // The schema: the IDL of the type as the wire describes it; bcnav's own IDL text only when
  // the type resolves nowhere (and this program knows it).
  std::string idl;
  if (resolved) {
    idl = introspect::to_idl(resolved->type);
    if (!idl.empty()) s.schema_source = introspect::to_string(resolved->source);
  }
  if (idl.empty()) {
    if (auto text = wire::omgidl_schema(s.type_name)) {
      idl = std::string(*text);
      s.schema_source = "generated";
    }
  }
  std::uint16_t schema = 0;
  if (!idl.empty()) {
    // Through the queue: its thread may be writing other topics' samples right now.
    schema = queue_.with_writer(
        [&](mcap::Writer& w) { return w.add_schema(s.type_name, "omgidl", idl); });
  } else {
    notes.push_back(t.name + ": type " + s.type_name +
                    " could not be resolved; recorded without a schema");
  }
  const introspect::EndpointQos& q = t.writers.front().qos;
  std::map<std::string, std::string> metadata{{"dds_type", s.type_name},
                                              {"qos", introspect::describe(q)},
                                              {"reliability", introspect::to_string(q.reliability)},
                                              {"durability", introspect::to_string(q.durability)},
                                              {"schema_source", s.schema_source}};
  const std::uint16_t channel = queue_.with_writer(
      [&](mcap::Writer& w) { return w.add_channel(schema, t.name, "cdr", std::move(metadata)); });

  std::lock_guard lock(s.mutex);
  for (const Pending& p : s.pending) {
    s.queue(queue_, channel, p.sequence, p.log_time_ns, p.publish_time_ns, p.data);
  }
  s.pending.clear();
  s.pending.shrink_to_fit();
  s.channel = channel;
}

void Recorder::on_sample(Stream& s, const introspect::RawSample& sample) {
  // RTPS sequence numbers count every sample a writer wrote; a jump means some never reached
  // this reader (overwritten in a keep-last history, or lost on a best-effort path).
  const std::int64_t seq = static_cast<std::int64_t>(sample.sequence.to64long());
  auto [it, first] = s.last_seq.try_emplace(sample.writer, seq);
  if (!first) {
    if (seq > it->second + 1) s.gaps.fetch_add(static_cast<std::uint64_t>(seq - it->second - 1));
    if (seq > it->second) it->second = seq;
  }
  const auto seq32 = static_cast<std::uint32_t>(seq);
  const std::uint64_t log_ns = to_ns(sample.reception_timestamp);
  const std::uint64_t pub_ns = to_ns(sample.source_timestamp);
  std::lock_guard lock(s.mutex);
  if (s.channel) {
    s.queue(queue_, *s.channel, seq32, log_ns, pub_ns, sample.cdr);
  } else {
    s.pending.push_back(Pending{seq32, log_ns, pub_ns,
                                std::vector<std::uint8_t>(sample.cdr.begin(), sample.cdr.end())});
  }
}

void Recorder::unsubscribe() {
  std::lock_guard lock(mutex_);
  for (auto& [name, s] : streams_) {
    if (!s->reader) continue;
    s->lost_final = s->reader->lost();
    s->reader.reset();
  }
}

std::vector<TopicReport> Recorder::report() const {
  std::lock_guard lock(mutex_);
  std::vector<TopicReport> out;
  for (const auto& [name, s] : streams_) {
    TopicReport r;
    r.topic = name;
    r.type_name = s->type_name;
    r.schema_source = s->schema_source;
    r.messages = s->messages.load();
    r.bytes = s->bytes.load();
    r.lost_gaps = s->gaps.load();
    r.dropped = s->dropped.load();
    r.lost_middleware = s->reader ? s->reader->lost() : s->lost_final;
    out.push_back(r);
  }
  return out;
}

std::size_t Recorder::subscribed() const {
  std::lock_guard lock(mutex_);
  return streams_.size();
}

}  // namespace bcnav::tools::record
