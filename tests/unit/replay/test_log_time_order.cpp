// LogTimeOrder: a recording written out of log-time order (as bcnav-record does for samples
// that waited for their type) is read back oldest first within the window; what is further out
// of order is delivered at once and counted; stopping early stops.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "hal/replay/log_time_order.hpp"

namespace bcnav::hal::replay {
namespace {

constexpr std::uint64_t kMs = 1'000'000;

MemorySource source_with(const std::vector<std::uint64_t>& log_ms) {
  MemorySource s("mem");
  for (std::uint64_t t : log_ms) {
    s.add("bcnav/scan", "bcnav::msg::LaserScan", t * kMs, t * kMs,
          {0, 1, 0, 0, static_cast<std::uint8_t>(t & 0xff)});
  }
  return s;
}

std::vector<std::uint64_t> read_ms(MessageSource& s, std::size_t stop_after = SIZE_MAX) {
  std::vector<std::uint64_t> out;
  s.read([&](const RecordedMessage& m) {
    out.push_back(m.log_time_ns / kMs);
    EXPECT_EQ(m.cdr.size(), 5u);
    EXPECT_EQ(m.cdr[4], static_cast<std::uint8_t>((m.log_time_ns / kMs) & 0xff));  // its own bytes
    return out.size() < stop_after;
  });
  return out;
}

TEST(LogTimeOrder, SortsWithinTheWindowAndKeepsTheFileOrderOfEqualTimes) {
  // A topic whose first samples were written late, after 300 ms of other topics.
  MemorySource file = source_with({100, 200, 300, 50, 60, 400, 400, 500});
  LogTimeOrder ordered(file, 1000 * kMs);
  EXPECT_EQ(read_ms(ordered), (std::vector<std::uint64_t>{50, 60, 100, 200, 300, 400, 400, 500}));
  EXPECT_EQ(ordered.late(), 0u);
  EXPECT_EQ(ordered.name(), "mem");
}

TEST(LogTimeOrder, FurtherOutOfOrderThanTheWindowIsDeliveredAtOnceAndCounted) {
  MemorySource file = source_with({0, 1000, 2000, 3000, 500, 4000});
  LogTimeOrder ordered(file, 1000 * kMs);
  // 0 and 1000 are released when 2000 arrives, 2000 at 3000; 500 is older than what went out.
  EXPECT_EQ(read_ms(ordered), (std::vector<std::uint64_t>{0, 1000, 2000, 500, 3000, 4000}));
  EXPECT_EQ(ordered.late(), 1u);
}

TEST(LogTimeOrder, StopsWhenTheCallbackSaysSo) {
  MemorySource file = source_with({30, 10, 20, 40});
  LogTimeOrder ordered(file, 1000 * kMs);
  EXPECT_EQ(read_ms(ordered, 2), (std::vector<std::uint64_t>{10, 20}));
}

}  // namespace
}  // namespace bcnav::hal::replay
