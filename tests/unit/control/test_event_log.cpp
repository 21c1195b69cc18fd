// The event log: what the control thread appends comes out in the CSV file, in order, with
// values that read back bit for bit.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "firmware_like/control/event_log.hpp"

namespace bcnav::test {
namespace {

using fw::control::EventLog;
using fw::control::LogKind;
using fw::control::LogRecord;

std::string temp_path(const char* stem) {
  return (std::filesystem::temp_directory_path() /
          (std::string(stem) + "-" + std::to_string(getpid()) + ".csv"))
      .string();
}

TEST(EventLog, WritesEveryRecordInOrderWithExactValues) {
  const std::string path = temp_path("bcnav-event-log");
  const double awkward = 0.1 + 0.2;  // not representable in short decimal
  {
    EventLog log(path);
    ASSERT_TRUE(log.enabled());
    for (int i = 0; i < 3000; ++i) {
      LogRecord r;
      r.kind = i % 2 ? LogKind::kTrain : LogKind::kDrive;
      r.stamp_ns = i * 50'000'000LL;
      r.tick = static_cast<std::uint64_t>(i);
      r.v = {awkward * i, -1.0 / 3.0, 0.0, 1e-300};
      log.append(r);
    }
  }  // the destructor drains and closes
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "kind,stamp_ns,tick,v0,v1,v2,v3,text");
  int n = 0;
  while (std::getline(in, line)) {
    char kind[16] = {};
    long long stamp = 0;
    unsigned long long tick = 0;
    double v0 = 0, v1 = 0, v2 = 0, v3 = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%15[^,],%lld,%llu,%lf,%lf,%lf,%lf", kind, &stamp, &tick,
                          &v0, &v1, &v2, &v3),
              7)
        << line;
    EXPECT_STREQ(kind, n % 2 ? "train" : "drive");
    EXPECT_EQ(stamp, n * 50'000'000LL);
    EXPECT_EQ(tick, static_cast<unsigned long long>(n));
    EXPECT_EQ(v0, awkward * n);
    EXPECT_EQ(v1, -1.0 / 3.0);
    EXPECT_EQ(v3, 1e-300);
    ++n;
  }
  EXPECT_EQ(n, 3000);
  std::remove(path.c_str());
}

TEST(EventLog, WithoutAPathRecordsNothing) {
  EventLog log("");
  EXPECT_FALSE(log.enabled());
  log.append(LogRecord{});
  EXPECT_EQ(log.written(), 0u);
}

TEST(EventLog, AnUnwritablePathIsAClearError) {
  try {
    EventLog log("/nonexistent-dir/x.csv");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.csv"), std::string::npos);
  }
}

}  // namespace
}  // namespace bcnav::test
