// The controller's flight log: what the loop decided, tick by tick, written to a CSV file by a
// thread of its own (PX4's logger idea). The control thread only appends fixed-size records
// to a single-producer single-consumer ring - no allocation, no system call; when the ring is
// full the record is dropped and counted rather than making the loop wait for the disk.
//
// Records: drive commands (the determinism check compares these between runs), training
// losses, safety interventions, failsafe transitions. Numbers are printed with 17 significant
// digits, so a value read back is bit-identical to the one logged.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>

namespace bcnav::fw::control {

enum class LogKind : std::uint8_t {
  kDrive = 1,         // v0 linear m/s, v1 angular rad/s, v2 stop (0/1), v3 source (Source)
  kTrain = 2,         // v0 loss, v1 samples trained, v2 label mean, v3 untrained loss
  kIntervention = 3,  // v0 interventions so far
  kFailsafe = 4,      // v0 active (0/1); text = the reason
  kContact = 5,       // v0 contacts so far
};
const char* to_string(LogKind kind);

struct LogRecord {
  LogKind kind = LogKind::kDrive;
  std::int64_t stamp_ns = 0;
  std::uint64_t tick = 0;
  std::array<double, 4> v{};
  std::array<char, 96> text{};  // NUL-terminated, may be empty
};

class EventLog {
 public:
  static constexpr std::size_t kCapacity = 8192;

  // An empty path makes a log that records nothing (append() returns at once).
  explicit EventLog(const std::string& path);
  ~EventLog();  // writes what is left and closes the file
  EventLog(const EventLog&) = delete;
  EventLog& operator=(const EventLog&) = delete;

  bool enabled() const { return file_ != nullptr; }
  // Control thread.
  void append(const LogRecord& record);
  std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }
  std::uint64_t written() const { return written_.load(std::memory_order_relaxed); }

 private:
  void run();
  bool drain();

  std::FILE* file_ = nullptr;
  std::unique_ptr<std::array<LogRecord, kCapacity>> ring_;
  std::atomic<std::uint64_t> head_{0};  // next slot the producer writes
  std::atomic<std::uint64_t> tail_{0};  // next slot the consumer reads
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<std::uint64_t> written_{0};
  std::atomic<bool> stopping_{false};
  std::thread thread_;
};

}  // namespace bcnav::fw::control
