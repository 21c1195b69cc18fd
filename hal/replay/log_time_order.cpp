#include "hal/replay/log_time_order.hpp"

#include <algorithm>
#include <map>
#include <utility>

namespace bcnav::hal::replay {

namespace {

// A message copied out of the source's buffer (valid only during its callback).
struct Held {
  std::string topic;
  std::string type_name;
  std::uint64_t index;
  std::uint64_t log_time_ns;
  std::uint64_t publish_time_ns;
  std::vector<std::uint8_t> cdr;

  RecordedMessage view() const {
    return RecordedMessage{topic, type_name, index, log_time_ns, publish_time_ns, cdr};
  }
};

}  // namespace

void LogTimeOrder::read(const std::function<bool(const RecordedMessage&)>& on_message) {
  late_ = 0;
  // Keyed by (log time, position in the file): equal times keep the file's order.
  std::map<std::pair<std::uint64_t, std::uint64_t>, Held> window;
  std::uint64_t newest = 0;
  std::uint64_t released_up_to = 0;  // log time of the last message delivered
  bool released_any = false;
  bool go_on = true;

  auto release = [&](auto it) {
    released_up_to = it->first.first;
    released_any = true;
    go_on = on_message(it->second.view());
    window.erase(it);
  };

  inner_.read([&](const RecordedMessage& m) {
    if (released_any && m.log_time_ns < released_up_to) {
      ++late_;  // too late to be put in its place: delivered now
      go_on = on_message(m);
      return go_on;
    }
    newest = std::max(newest, m.log_time_ns);
    window.emplace(std::pair{m.log_time_ns, m.index},
                   Held{std::string(m.topic), std::string(m.type_name), m.index, m.log_time_ns,
                        m.publish_time_ns, std::vector<std::uint8_t>(m.cdr.begin(), m.cdr.end())});
    while (go_on && !window.empty() && window.begin()->first.first + window_ns_ <= newest) {
      release(window.begin());
    }
    return go_on;
  });
  while (go_on && !window.empty()) release(window.begin());
}

}  // namespace bcnav::hal::replay
