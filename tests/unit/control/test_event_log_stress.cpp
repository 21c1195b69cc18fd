// The event log's ring (firmware_like/control/event_log) with its two threads at full load: a
// producer thread appending while the log's own thread drains, the ring wrapping many times.
// Every record reaches the file whole and in order, and appended = written + dropped. Label
// tsan: ThreadSanitizer checks the ring's hand-over too.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>

#include "firmware_like/control/event_log.hpp"
#include "tests/support/temp_files.hpp"

namespace bcnav::test {
namespace {

using namespace std::chrono_literals;
using fw::control::EventLog;
using fw::control::LogKind;
using fw::control::LogRecord;

LogRecord record(std::uint64_t tick) {
  LogRecord r;
  r.kind = tick % 3 == 0 ? LogKind::kTrain : LogKind::kDrive;
  r.stamp_ns = static_cast<std::int64_t>(tick) * 50'000'000LL;
  r.tick = tick;
  const double t = static_cast<double>(tick);
  r.v = {t, -t, t * 0.5, t + 0.25};
  std::snprintf(r.text.data(), r.text.size(), "record %llu", static_cast<unsigned long long>(tick));
  return r;
}

struct FileCheck {
  std::uint64_t lines = 0;
  std::uint64_t torn = 0;       // a field that does not belong to the record's tick
  std::uint64_t backwards = 0;  // a tick not after the one before it
};

FileCheck check_file(const std::string& path) {
  FileCheck c;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  long long previous = -1;
  while (std::getline(in, line)) {
    ++c.lines;
    char kind[16] = {};
    char text[97] = {};
    long long stamp = 0;
    unsigned long long tick = 0;
    double v0 = 0, v1 = 0, v2 = 0, v3 = 0;
    if (std::sscanf(line.c_str(), "%15[^,],%lld,%llu,%lf,%lf,%lf,%lf,\"%96[^\"]\"", kind, &stamp,
                    &tick, &v0, &v1, &v2, &v3, text) != 8) {
      ++c.torn;
      continue;
    }
    const LogRecord want = record(tick);
    const bool whole = std::string(kind) == fw::control::to_string(want.kind) &&
                       stamp == want.stamp_ns && v0 == want.v[0] && v1 == want.v[1] &&
                       v2 == want.v[2] && v3 == want.v[3] && std::string(text) == want.text.data();
    c.torn += !whole;
    c.backwards += static_cast<long long>(tick) <= previous;
    previous = static_cast<long long>(tick);
  }
  return c;
}

// The producer keeps the ring about half full (it waits for the writer thread, bounded), so
// the ring wraps many times with both threads working on it, and nothing is dropped.
TEST(EventLogStress, ARingThatWrapsManyTimesWritesEveryRecordWholeAndInOrder) {
  constexpr std::uint64_t kRecords = 12 * EventLog::kCapacity;
  const std::string path = temp_path("event_log_stress.csv");
  std::uint64_t written = 0;
  std::uint64_t dropped = 0;
  bool kept_up = true;
  {
    EventLog log(path);
    ASSERT_TRUE(log.enabled());
    std::thread producer([&] {
      const auto deadline = std::chrono::steady_clock::now() + 60s;
      for (std::uint64_t tick = 0; tick < kRecords; ++tick) {
        while (tick - log.written() >= EventLog::kCapacity / 2) {
          if (std::chrono::steady_clock::now() > deadline) {
            kept_up = false;  // the writer thread made no progress for a minute
            return;
          }
          std::this_thread::sleep_for(100us);
        }
        log.append(record(tick));
      }
    });
    producer.join();
    ASSERT_TRUE(kept_up) << "the log's thread stopped draining the ring";
    dropped = log.dropped();
  }  // the destructor drains what is left
  const FileCheck c = check_file(path);
  written = c.lines;
  EXPECT_EQ(dropped, 0u) << "the producer never let the ring fill";
  EXPECT_EQ(written, kRecords);
  EXPECT_EQ(c.torn, 0u) << "records read while they were being written";
  EXPECT_EQ(c.backwards, 0u);
}

// A producer that does not wait overruns the ring: records are dropped and counted, and what
// reaches the file is still whole and in order.
TEST(EventLogStress, AnOverrunRingDropsAndCountsButNeverTearsARecord) {
  constexpr std::uint64_t kRecords = 6 * EventLog::kCapacity;
  const std::string path = temp_path("event_log_overrun.csv");
  std::uint64_t dropped = 0;
  std::uint64_t written = 0;
  {
    EventLog log(path);
    std::thread producer([&] {
      for (std::uint64_t tick = 0; tick < kRecords; ++tick) log.append(record(tick));
    });
    producer.join();
    dropped = log.dropped();
    written = log.written();
  }
  const FileCheck c = check_file(path);
  EXPECT_LE(written, c.lines);  // the destructor wrote the rest
  EXPECT_EQ(c.lines + dropped, kRecords) << "every record is either written or counted";
  EXPECT_EQ(c.torn, 0u);
  EXPECT_EQ(c.backwards, 0u);
}

}  // namespace
}  // namespace bcnav::test
