#include "firmware_like/control/event_log.hpp"

#include <chrono>
#include <stdexcept>

namespace bcnav::fw::control {

const char* to_string(LogKind kind) {
  switch (kind) {
    case LogKind::kDrive:
      return "drive";
    case LogKind::kTrain:
      return "train";
    case LogKind::kIntervention:
      return "intervention";
    case LogKind::kFailsafe:
      return "failsafe";
    case LogKind::kContact:
      return "contact";
  }
  return "?";
}

EventLog::EventLog(const std::string& path) {
  if (path.empty()) return;
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) throw std::runtime_error("cannot write the event log " + path);
  std::fputs("kind,stamp_ns,tick,v0,v1,v2,v3,text\n", file_);
  ring_ = std::make_unique<std::array<LogRecord, kCapacity>>();
  thread_ = std::thread([this] { run(); });
}

EventLog::~EventLog() {
  if (file_ == nullptr) return;
  stopping_.store(true);
  thread_.join();
  drain();
  std::fclose(file_);
}

void EventLog::append(const LogRecord& record) {
  if (file_ == nullptr) return;
  const std::uint64_t head = head_.load(std::memory_order_relaxed);
  if (head - tail_.load(std::memory_order_acquire) >= kCapacity) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  (*ring_)[head % kCapacity] = record;
  head_.store(head + 1, std::memory_order_release);
}

bool EventLog::drain() {
  const std::uint64_t head = head_.load(std::memory_order_acquire);
  std::uint64_t tail = tail_.load(std::memory_order_relaxed);
  if (tail == head) return false;
  for (; tail != head; ++tail) {
    const LogRecord& r = (*ring_)[tail % kCapacity];
    std::fprintf(file_, "%s,%lld,%llu,%.17g,%.17g,%.17g,%.17g,\"%s\"\n", to_string(r.kind),
                 static_cast<long long>(r.stamp_ns), static_cast<unsigned long long>(r.tick),
                 r.v[0], r.v[1], r.v[2], r.v[3], r.text.data());
    tail_.store(tail + 1, std::memory_order_release);
    written_.fetch_add(1, std::memory_order_relaxed);
  }
  std::fflush(file_);
  return true;
}

void EventLog::run() {
  while (!stopping_.load()) {
    if (!drain()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

}  // namespace bcnav::fw::control
