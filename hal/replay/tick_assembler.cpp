#include "hal/replay/tick_assembler.hpp"

#include <algorithm>
#include <string_view>

#include "hal/replay/cdr_decode.hpp"

namespace bcnav::hal::replay {

namespace {

constexpr std::string_view kClockTopic = "bcnav/clock";
constexpr std::string_view kDriveTopic = "bcnav/drive";
constexpr std::array<std::string_view, kStreams> kStreamTopics{"bcnav/scan", "bcnav/pose",
                                                               "bcnav/camera", "bcnav/contact"};

constexpr std::uint8_t bit(std::size_t s) {
  return static_cast<std::uint8_t>(1u << s);
}

// The newest few samples of one topic, each decoded in place into a slot allocated up front.
// More than one because a topic may run a tick ahead of another one in the recorder's receive
// order; four covers that with room to spare.
template <class T>
class StampRing {
 public:
  static constexpr std::size_t kSlots = 4;
  StampRing() {
    for (auto& s : slots_) s = std::make_unique<T>();
  }
  T& next() { return *slots_[head_]; }
  void commit(std::int64_t stamp) {
    stamps_[head_] = stamp;
    head_ = (head_ + 1) % kSlots;
    count_ = std::min(count_ + 1, kSlots);
    newest_ = stamp;
  }
  // The newest sample stamped `stamp` (a resend has the same stamp and the same content).
  const T* find(std::int64_t stamp) const {
    for (std::size_t i = 1; i <= count_; ++i) {
      const std::size_t k = (head_ + kSlots - i) % kSlots;
      if (stamps_[k] == stamp) return slots_[k].get();
    }
    return nullptr;
  }
  const std::optional<std::int64_t>& newest() const { return newest_; }

 private:
  std::array<std::unique_ptr<T>, kSlots> slots_;
  std::array<std::int64_t, kSlots> stamps_{};
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  std::optional<std::int64_t> newest_;
};

}  // namespace

const char* topic_of(Stream s) {
  return kStreamTopics[s].data();
}

struct TickAssembler::Slots {
  msg::LaserScanPubSubType scan_type;
  msg::Pose2DPubSubType pose_type;
  msg::CameraFramePubSubType camera_type;
  msg::ContactPubSubType contact_type;
  msg::SimTickPubSubType clock_type;
  msg::DriveCommandPubSubType drive_type;

  StampRing<msg::LaserScan> scan;
  StampRing<msg::Pose2D> pose;
  StampRing<msg::CameraFrame> camera;
  std::vector<msg::Contact> contacts;  // received, not yet handed on with a tick
  std::vector<msg::Contact> released;  // the contacts of the tick being handed on
  std::optional<std::int64_t> newest_contact;
  msg::Contact contact_in;
  msg::SimTick tick_in;
  msg::SimTick pending;
  msg::DriveCommand drive_in;
};

TickAssembler::TickAssembler(std::string source_name, TickSink& sink)
    : source_(std::move(source_name)), sink_(sink), slots_(std::make_unique<Slots>()) {
  slots_->contacts.reserve(64);
  slots_->released.reserve(64);
}

TickAssembler::~TickAssembler() = default;

bool TickAssembler::add(const RecordedMessage& m) {
  if (stopped_) return false;
  ++counters_.messages;
  if (topics_.size() < 64) topics_.emplace(m.topic);
  Slots& s = *slots_;
  auto check_type = [&](const char* expected) {
    if (!m.type_name.empty() && m.type_name != expected) {
      throw ReplayError("recording " + source_ + ": topic " + std::string(m.topic) +
                        " carries type " + std::string(m.type_name) + ", expected " + expected);
    }
  };
  if (m.topic == kClockTopic) {
    check_type(s.clock_type.getName());
    return on_clock(m);
  }
  if (m.topic == kDriveTopic) {
    check_type(s.drive_type.getName());
    decode_cdr(s.drive_type, source_, m, s.drive_in);
    ++counters_.drive_commands;
    sink_.on_recorded_drive(s.drive_in);
    return true;
  }
  if (m.topic == kStreamTopics[kScan]) {
    check_type(s.scan_type.getName());
    decode_cdr(s.scan_type, source_, m, s.scan.next());
    s.scan.commit(s.scan.next().header().stamp_ns());
    seen_[kScan] = true;
  } else if (m.topic == kStreamTopics[kPose]) {
    check_type(s.pose_type.getName());
    decode_cdr(s.pose_type, source_, m, s.pose.next());
    s.pose.commit(s.pose.next().header().stamp_ns());
    seen_[kPose] = true;
  } else if (m.topic == kStreamTopics[kCamera]) {
    check_type(s.camera_type.getName());
    decode_cdr(s.camera_type, source_, m, s.camera.next());
    s.camera.commit(s.camera.next().header().stamp_ns());
    seen_[kCamera] = true;
  } else if (m.topic == kStreamTopics[kContact]) {
    check_type(s.contact_type.getName());
    decode_cdr(s.contact_type, source_, m, s.contact_in);
    s.contacts.push_back(s.contact_in);
    const std::int64_t stamp = s.contact_in.header().stamp_ns();
    if (!s.newest_contact || stamp > *s.newest_contact) s.newest_contact = stamp;
    seen_[kContact] = true;
  } else {
    ++counters_.other;
    return true;
  }
  return ready() ? release() : true;
}

bool TickAssembler::on_clock(const RecordedMessage& m) {
  Slots& s = *slots_;
  decode_cdr(s.clock_type, source_, m, s.tick_in);
  const msg::SimTick& t = s.tick_in;
  if (t.clock_mode() != msg::CLOCK_MODE_LOCKSTEP) {
    throw ReplayError("recording " + source_ + ": bcnav/clock message #" + std::to_string(m.index) +
                      " (tick " + std::to_string(t.tick()) +
                      ") is from a real-time simulation; only lockstep recordings can be "
                      "replayed tick by tick");
  }
  if (newest_tick_ && t.tick() <= *newest_tick_) {
    if (t.tick() < *newest_tick_) {
      ++counters_.backwards;
      return true;
    }
    ++counters_.repeated;
    if (pending_index_) {
      // The resend does not carry the contacts again: stop waiting for them.
      waived_ = static_cast<std::uint8_t>(waived_ | bit(kContact));
      if (ready()) return release();
    }
    return true;
  }
  if (pending_index_ && !release()) return false;  // superseded: it goes with what it has
  s.pending = t;
  pending_index_ = m.index;
  newest_tick_ = t.tick();
  waived_ = 0;
  return ready() ? release() : true;
}

bool TickAssembler::ready() const {
  if (!pending_index_) return false;
  const Slots& s = *slots_;
  const std::int64_t stamp = s.pending.header().stamp_ns();
  const std::array<const std::optional<std::int64_t>*, kStreams> newest{
      &s.scan.newest(), &s.pose.newest(), &s.camera.newest(), &s.newest_contact};
  for (std::size_t k = 0; k < kStreams; ++k) {
    if ((s.pending.published() & bit(k)) == 0 || (waived_ & bit(k)) != 0) continue;
    if (!*newest[k] || **newest[k] < stamp) return false;
  }
  return true;
}

void TickAssembler::fail_missing_topic(Stream st) const {
  std::string seen;
  for (const std::string& t : topics_) seen += (seen.empty() ? "" : ", ") + t;
  throw ReplayError("recording " + source_ + ": bcnav/clock message #" +
                    std::to_string(*pending_index_) + " (tick " +
                    std::to_string(slots_->pending.tick()) + ") lists " +
                    std::string(kStreamTopics[st]) + ", but the recording has no " +
                    std::string(kStreamTopics[st]) + " message up to there (topics: " + seen + ")");
}

bool TickAssembler::release() {
  Slots& s = *slots_;
  const std::int64_t stamp = s.pending.header().stamp_ns();
  const std::uint8_t listed = s.pending.published();
  AssembledTick out;
  out.tick = &s.pending;
  out.message_index = *pending_index_;
  for (std::size_t k = 0; k < kStreams; ++k) {
    if ((listed & bit(k)) != 0 && !seen_[k]) fail_missing_topic(static_cast<Stream>(k));
  }
  if ((listed & bit(kScan)) != 0) out.scan = s.scan.find(stamp);
  if ((listed & bit(kPose)) != 0) out.pose = s.pose.find(stamp);
  if ((listed & bit(kCamera)) != 0) out.camera = s.camera.find(stamp);
  // Every contact event up to this tick, in the order received; later ones wait.
  s.released.clear();
  auto keep = s.contacts.begin();
  for (auto it = s.contacts.begin(); it != s.contacts.end(); ++it) {
    if (it->header().stamp_ns() <= stamp) {
      s.released.push_back(*it);
    } else {
      *keep++ = *it;
    }
  }
  s.contacts.erase(keep, s.contacts.end());
  out.contacts = s.released;
  const bool contact_here = std::any_of(s.released.begin(), s.released.end(), [&](const auto& c) {
    return c.header().stamp_ns() == stamp;
  });
  if ((listed & bit(kScan)) && out.scan == nullptr) out.missing |= bit(kScan);
  if ((listed & bit(kPose)) && out.pose == nullptr) out.missing |= bit(kPose);
  if ((listed & bit(kCamera)) && out.camera == nullptr) out.missing |= bit(kCamera);
  if ((listed & bit(kContact)) && !contact_here && (waived_ & bit(kContact)) == 0) {
    out.missing |= bit(kContact);
  }
  if (out.missing != 0) ++counters_.incomplete;
  ++counters_.ticks;
  pending_index_.reset();
  if (!sink_.on_tick(out)) stopped_ = true;
  return !stopped_;
}

bool TickAssembler::finish() {
  if (pending_index_ && !stopped_) release();
  if (counters_.ticks == 0 && !stopped_) {
    std::string seen;
    for (const std::string& t : topics_) seen += (seen.empty() ? "" : ", ") + t;
    throw ReplayError("recording " + source_ + " has no bcnav/clock (SimTick) messages: " +
                      "nothing to replay tick by tick (topics: " +
                      (seen.empty() ? std::string("none") : seen) + ")");
  }
  return !stopped_;
}

}  // namespace bcnav::hal::replay
