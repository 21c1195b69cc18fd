// A message source read back in log-time order. An MCAP file's data section is in the order the
// recorder wrote it, which is not always log-time order: samples that waited while their
// topic's type was resolved are written after later samples of other topics. Timed replay
// needs log-time order (a message earlier than the one before it would otherwise be "due" in
// the past, or - with unsigned arithmetic - in ten thousand years).
//
// Messages are held in a window of `window_ns` of log time and released oldest first once a
// message that much newer has been read; the window bounds memory (a 2 s window of a full run
// is about 15 MB) instead of sorting the whole file. A message older than one already released
// (out of order by more than the window) is still delivered, at once, and counted as late.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hal/replay/message_source.hpp"

namespace bcnav::hal::replay {

class LogTimeOrder final : public MessageSource {
 public:
  LogTimeOrder(MessageSource& inner, std::uint64_t window_ns)
      : inner_(inner), window_ns_(window_ns) {}

  const std::string& name() const override { return inner_.name(); }
  void read(const std::function<bool(const RecordedMessage&)>& on_message) override;
  std::vector<SourceDamage> damage() const override { return inner_.damage(); }

  // Messages delivered after a later one, since they came more than the window out of order.
  std::uint64_t late() const { return late_; }

 private:
  MessageSource& inner_;
  std::uint64_t window_ns_;
  std::uint64_t late_ = 0;
};

}  // namespace bcnav::hal::replay
