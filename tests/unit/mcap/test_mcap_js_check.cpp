// An independent reader checks our recordings: tests/js/check_mcap.mjs opens them with
// Foxglove's @mcap/core indexed reader and decodes every message from its embedded "omgidl"
// schema (wire::omgidl_schema) with @foxglove/omgidl-serialization. The messages are the CDR
// bytes of the generated Fast DDS types, as the recorder stores them, in zstd and lz4 chunks.
// Needs node and tests/js/node_modules (tools/setup.sh runs npm ci); skipped without them.
#include <bcnav_msgs/CameraFramePubSubTypes.h>
#include <bcnav_msgs/ControllerStatusPubSubTypes.h>
#include <bcnav_msgs/LaserScanPubSubTypes.h>
#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "idl/mcap/mcap.hpp"
#include "idl/wire/schema_text.hpp"
#include "idl/wire/topics.hpp"
#include "tests/unit/mcap/mcap_test_util.hpp"

namespace bcnav::mcap {
namespace {

namespace fs = std::filesystem;

constexpr const char* kNode = BCNAV_NODE;
constexpr const char* kJsDir = BCNAV_JS_DIR;

struct NodeRun {
  int status = -1;
  std::string output;
};

NodeRun run(const std::string& command) {
  NodeRun r;
  std::FILE* p = ::popen((command + " 2>&1").c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), p) != nullptr) r.output += buf.data();
  const int st = ::pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

// Bytes of the serialized payload, 4-byte encapsulation header included: what travelled.
template <typename PubSub, typename Sample>
std::vector<std::uint8_t> cdr(const Sample& s) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  EXPECT_TRUE(type.serialize(const_cast<Sample*>(&s), &payload));
  return {payload.data, payload.data + payload.length};
}

std::uint16_t channel_for(Writer& w, wire::TopicId id) {
  const wire::TopicSpec& t = wire::spec(id);
  const auto schema = wire::omgidl_schema(t.type_name);
  EXPECT_TRUE(schema.has_value()) << t.type_name;
  const auto sid = w.add_schema(std::string(t.type_name), "omgidl", std::string(*schema));
  return w.add_channel(sid, std::string(t.name), "cdr");
}

constexpr float kIncrement = static_cast<float>(2.0 * std::numbers::pi / 360.0);

// 10 scans, 3 camera frames, 2 status messages; `broken_scan` appends a scan whose bytes are
// cut short.
void record(const std::string& path, Compression c, bool broken_scan = false) {
  WriterOptions o;
  o.compression = c;
  o.chunk_bytes = 64 * 1024;
  Writer w(path, o);
  const auto scan_ch = channel_for(w, wire::TopicId::kScan);
  const auto cam_ch = channel_for(w, wire::TopicId::kCamera);
  const auto status_ch = channel_for(w, wire::TopicId::kStatus);
  for (std::uint32_t i = 0; i < 10; ++i) {
    msg::LaserScan s;
    s.header().stamp_ns(50'000'000ll * i);
    s.header().seq(i);
    s.angle_min_rad(0.0f);
    s.angle_increment_rad(kIncrement);
    s.range_min_m(0.05f);
    s.range_max_m(12.0f);
    s.count(360);
    for (std::size_t k = 0; k < s.ranges_m().size(); ++k)
      s.ranges_m()[k] =
          k < 360 ? 0.5f + 0.01f * static_cast<float>(k) + static_cast<float>(i) : 12.0f;
    const std::uint64_t t = 50'000'000ull * i;
    w.write(scan_ch, i, t, t, cdr<msg::LaserScanPubSubType>(s));
    if (i % 4 == 0) {
      msg::CameraFrame f;
      f.header().stamp_ns(static_cast<std::int64_t>(t));
      f.header().seq(i / 4);
      f.hfov_rad(1.0471976f);
      f.width(64);
      f.height(48);
      f.step_bytes(64 * 3);
      f.encoding(1);
      for (std::size_t k = 0; k < 64u * 48u * 3u; ++k)
        f.data()[k] = static_cast<std::uint8_t>(k * 7 + i);
      w.write(cam_ch, i / 4, t, t, cdr<msg::CameraFramePubSubType>(f));
    }
    if (i % 5 == 4) {
      msg::ControllerStatus st;
      st.header().stamp_ns(static_cast<std::int64_t>(t));
      st.header().seq(i / 5);
      st.mode("test");
      st.failsafe_active(i == 9);
      st.failsafe_reason(i == 9 ? "bcnav/scan stale 120 ms" : "");
      st.ticks(1'234'567'890'123ull + i);
      st.jitter_max_us(17.25);
      st.stage_count(2);
      st.stage_names("laser,cnn");
      st.stage_calls()[0] = 100 + i;
      st.stage_mean_us()[0] = 41.5;
      st.stage_calls()[1] = 50;
      st.stage_mean_us()[1] = 812.5;
      st.stage_max_us()[1] = 1500.0;
      st.train_loss(0.125f);
      st.train_steps(9'007'199'254'740'993ull);  // 2^53 + 1: exact only as a 64-bit integer
      st.interventions(3);
      w.write(status_ch, i / 5, t, t, cdr<msg::ControllerStatusPubSubType>(st));
    }
  }
  if (broken_scan) {
    msg::LaserScan s;
    s.header().seq(10);
    auto bytes = cdr<msg::LaserScanPubSubType>(s);
    bytes.resize(40);  // the ray array is cut off
    w.write(scan_ch, 10, 600'000'000, 600'000'000, bytes);
  }
  w.close();
}

const char* kExpect = R"({
  "counts": {"bcnav/scan": 10, "bcnav/camera": 3, "bcnav/status": 2},
  "messages": [
    {"topic": "bcnav/scan", "seq": 5,
     "fields": {"header.stamp_ns": 250000000, "count": 360, "ranges_m.0": 5.5,
                "ranges_m.359": 9.09, "ranges_m.1439": 12, "angle_increment_rad": 0.0174532925,
                "range_min_m": 0.05}},
    {"topic": "bcnav/camera", "seq": 2,
     "fields": {"width": 64, "height": 48, "encoding": 1, "data.0": 8, "data.1": 15,
                "hfov_rad": 1.0471976}},
    {"topic": "bcnav/status", "seq": 1,
     "fields": {"mode": "test", "failsafe_active": true,
                "failsafe_reason": "bcnav/scan stale 120 ms", "ticks": 1234567890132,
                "stage_names": "laser,cnn", "stage_mean_us.1": 812.5, "stage_calls.0": 109,
                "train_loss": 0.125, "train_steps": "9007199254740993", "interventions": 3}}
  ]
})";

class McapJsCheck : public ::testing::TestWithParam<Compression> {
 protected:
  void SetUp() override {
    if (std::string(kNode).empty() || std::string(kNode).ends_with("NOTFOUND"))
      GTEST_SKIP() << "node not found at configure time: JavaScript check skipped";
    if (!fs::exists(fs::path(kJsDir) / "node_modules" / "@mcap" / "core"))
      GTEST_SKIP() << kJsDir << "/node_modules missing (run tools/setup.sh or npm ci there): "
                   << "JavaScript check skipped";
    base_ = test::temp_path("js_" + std::string(name_of(GetParam())));
  }
  void TearDown() override {
    for (const char* ext : {".mcap", ".json"}) fs::remove(base_ + ext);
  }
  NodeRun check(const std::string& expect_json) {
    std::ofstream(base_ + ".json") << expect_json;
    return run("'" + std::string(kNode) + "' '" + kJsDir + "/check_mcap.mjs' '" + base_ +
               ".mcap' --expect '" + base_ + ".json'");
  }
  std::string base_;
};

TEST_P(McapJsCheck, EveryMessageDecodesAsWritten) {
  record(base_ + ".mcap", GetParam());
  const NodeRun r = check(kExpect);
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("bcnav/scan: 10 messages"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("every message decoded"), std::string::npos) << r.output;
}

TEST_P(McapJsCheck, AWrongExpectedValueFails) {
  record(base_ + ".mcap", GetParam());
  std::string wrong = kExpect;
  wrong.replace(wrong.find("\"ranges_m.0\": 5.5"), 17, "\"ranges_m.0\": 5.6");
  const NodeRun r = check(wrong);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("topic bcnav/scan: seq 5: field ranges_m.0: expected 5.6, got 5.5"),
            std::string::npos)
      << r.output;
}

TEST_P(McapJsCheck, AWrongCountFails) {
  record(base_ + ".mcap", GetParam());
  std::string wrong = kExpect;
  wrong.replace(wrong.find("\"bcnav/camera\": 3"), 17, "\"bcnav/camera\": 4");
  const NodeRun r = check(wrong);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("topic bcnav/camera: expected 4 messages, got 3"), std::string::npos)
      << r.output;
}

TEST_P(McapJsCheck, AMessageThatDoesNotDecodeFails) {
  record(base_ + ".mcap", GetParam(), /*broken_scan=*/true);
  const NodeRun r = check("{}");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("topic bcnav/scan: message 10 (log time 600000000) does not decode"),
            std::string::npos)
      << r.output;
}

INSTANTIATE_TEST_SUITE_P(Compressions, McapJsCheck,
                         ::testing::Values(Compression::kZstd, Compression::kLz4),
                         [](const auto& param_info) {
                           return std::string(name_of(param_info.param));
                         });

}  // namespace
}  // namespace bcnav::mcap
