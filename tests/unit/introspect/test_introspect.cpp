// bcnav_introspect offline: to_idl of every bcnav type from its generated TypeObject, the
// printers on DynamicData decoded from CDR the generated PubSubTypes wrote, the QoS rules.
#include <fastrtps/types/DynamicDataFactory.h>
#include <fastrtps/types/DynamicType.h>
#include <fastrtps/types/DynamicTypeBuilderFactory.h>
#include <fastrtps/types/DynamicTypeBuilderPtr.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "bcnav_msgs/ControllerStatusPubSubTypes.h"
#include "bcnav_msgs/LaserScanPubSubTypes.h"
#include "idl/wire/topics.hpp"
#include "tools/introspect/decoder.hpp"
#include "tools/introspect/idl_writer.hpp"
#include "tools/introspect/printer.hpp"
#include "tools/introspect/qos_match.hpp"
#include "tools/introspect/type_resolver.hpp"

namespace bcnav::tools::introspect {
namespace {

namespace xt = eprosima::fastrtps::types;

xt::DynamicType_ptr generated(const std::string& name) {
  auto t = TypeResolver::from_generated(name);
  if (!t) ADD_FAILURE() << "no generated TypeObject for " << name;
  return t;
}

template <class PubSub>
std::vector<std::uint8_t> serialize(typename PubSub::type& sample) {
  PubSub ps;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(ps.getSerializedSizeProvider(&sample)());
  EXPECT_TRUE(ps.serialize(&sample, &payload));
  return {payload.data, payload.data + payload.length};
}

TEST(IdlText, EveryBcnavTypeHasItsStructAndDependenciesFirst) {
  for (const auto& spec : wire::kTopics) {
    const std::string name(spec.type_name);
    auto type = generated(name);
    ASSERT_TRUE(type) << name;
    const std::string idl = to_idl(type);
    const std::string local = name.substr(name.rfind("::") + 2);
    const auto own = idl.find("struct " + local + " {");
    ASSERT_NE(own, std::string::npos) << idl;
    const auto header = idl.find("struct SampleHeader {");
    ASSERT_NE(header, std::string::npos) << idl;
    EXPECT_LT(header, own) << "dependencies must come first:\n" << idl;
    EXPECT_NE(idl.find("bcnav::msg::SampleHeader header;"), std::string::npos) << idl;
    EXPECT_NE(idl.find("module bcnav {"), std::string::npos);
    EXPECT_NE(idl.find("@final"), std::string::npos) << idl;
  }
}

TEST(IdlText, ArraysStringsAndSequencesKeepTheirBounds) {
  const std::string scan = to_idl(generated("bcnav::msg::LaserScan"));
  EXPECT_NE(scan.find("float ranges_m[1440];"), std::string::npos) << scan;
  EXPECT_NE(scan.find("uint32 count;"), std::string::npos) << scan;
  const std::string camera = to_idl(generated("bcnav::msg::CameraFrame"));
  EXPECT_NE(camera.find("octet data[196608];"), std::string::npos) << camera;
  const std::string status = to_idl(generated("bcnav::msg::ControllerStatus"));
  EXPECT_NE(status.find("string<16> mode;"), std::string::npos) << status;
  EXPECT_NE(status.find("string<128> failsafe_reason;"), std::string::npos) << status;
  EXPECT_NE(status.find("double stage_mean_us[8];"), std::string::npos) << status;
  EXPECT_NE(status.find("string<128> stage_names;"), std::string::npos) << status;

  // Sequences (no bcnav type has one: see idl/ControllerStatus.idl), of a type built at run
  // time.
  auto* f = xt::DynamicTypeBuilderFactory::get_instance();
  xt::DynamicTypeBuilder_ptr b = f->create_struct_builder();
  b->set_name("demo::Series");
  b->add_member(0, "values", f->create_sequence_builder(f->create_uint32_type(), 8)->build());
  b->add_member(1, "labels", f->create_sequence_builder(f->create_string_type(16), 20)->build());
  const std::string series = to_idl(b->build());
  EXPECT_NE(series.find("sequence<uint32, 8> values;"), std::string::npos) << series;
  EXPECT_NE(series.find("sequence<string<16>, 20> labels;"), std::string::npos) << series;
}

msg::LaserScan make_scan() {
  msg::LaserScan s;
  s.header().stamp_ns(123456789);
  s.header().seq(42);
  s.angle_increment_rad(0.25f);
  s.range_max_m(4.0f);
  s.count(24);
  for (std::uint32_t i = 0; i < 24; ++i) s.ranges_m()[i] = 0.5f + static_cast<float>(i);
  return s;
}

TEST(Printer, TextAbbreviatesArraysUnlessFull) {
  auto type = generated("bcnav::msg::LaserScan");
  auto scan = make_scan();
  Decoder decoder(type);
  auto data = decoder.decode(serialize<msg::LaserScanPubSubType>(scan));
  const std::string text = to_text(*data, type, {false, 3});
  EXPECT_NE(text.find("header:\n  stamp_ns: 123456789\n  seq: 42\n"), std::string::npos) << text;
  EXPECT_NE(text.find("count: 24\n"), std::string::npos) << text;
  EXPECT_NE(text.find("ranges_m: [0.5, 1.5, 2.5, … (1440 items)]"), std::string::npos) << text;
  const std::string full = to_text(*data, type, {true, 3});
  EXPECT_EQ(full.find("items)"), std::string::npos);
  EXPECT_NE(full.find("23.5, 0, 0"), std::string::npos);
}

TEST(Printer, FieldByDottedPath) {
  auto type = generated("bcnav::msg::LaserScan");
  auto scan = make_scan();
  auto data = Decoder(type).decode(serialize<msg::LaserScanPubSubType>(scan));
  EXPECT_EQ(field_text(*data, type, "header.seq"), "42");
  EXPECT_EQ(field_text(*data, type, "ranges_m.3"), "3.5");
  EXPECT_EQ(field_text(*data, type, "header"), "stamp_ns: 123456789\nseq: 42\n");
  EXPECT_THROW(field_text(*data, type, "header.sequence"), std::invalid_argument);
  EXPECT_THROW(field_text(*data, type, "ranges_m.1440"), std::invalid_argument);
  EXPECT_THROW(field_text(*data, type, "count.x"), std::invalid_argument);
}

TEST(Printer, CsvHeaderAndRowAgree) {
  auto type = generated("bcnav::msg::LaserScan");
  auto scan = make_scan();
  auto data = Decoder(type).decode(serialize<msg::LaserScanPubSubType>(scan));
  const auto header = csv_header(type, {false, 2});
  const auto row = csv_row(*data, type, {false, 2});
  const std::vector<std::string> want_header{
      "header.stamp_ns", "header.seq", "angle_min_rad", "angle_increment_rad", "range_min_m",
      "range_max_m",     "count",      "ranges_m.0",    "ranges_m.1"};
  EXPECT_EQ(header, want_header);
  ASSERT_EQ(row.size(), header.size());
  EXPECT_EQ(row[1], "42");
  EXPECT_EQ(row[8], "1.5");
  EXPECT_EQ(csv_header(type, {true, 2}).size(), 7u + 1440u);
  EXPECT_EQ(csv_line({"a", "b,c", "d\"e"}), "a,\"b,c\",\"d\"\"e\"");
}

TEST(Printer, ArraysAndStringsOfTheStatus) {
  auto type = generated("bcnav::msg::ControllerStatus");
  msg::ControllerStatus st;
  st.mode("test");
  st.stage_count(2);
  st.stage_names("sense,act");
  st.stage_calls()[1] = 7;
  auto data = Decoder(type).decode(serialize<msg::ControllerStatusPubSubType>(st));
  EXPECT_EQ(field_text(*data, type, "mode"), "test");
  EXPECT_EQ(field_text(*data, type, "stage_names"), "sense,act");
  EXPECT_EQ(field_text(*data, type, "stage_calls.1"), "7");
  const auto header = csv_header(type, {false, 8});
  const auto row = csv_row(*data, type, {false, 8});
  ASSERT_EQ(header.size(), row.size());
  const auto col = std::find(header.begin(), header.end(), "stage_calls.1");
  ASSERT_NE(col, header.end());
  EXPECT_EQ(row[static_cast<std::size_t>(col - header.begin())], "7");
}

TEST(Printer, SequenceOfARunTimeType) {
  auto* f = xt::DynamicTypeBuilderFactory::get_instance();
  xt::DynamicTypeBuilder_ptr b = f->create_struct_builder();
  b->set_name("demo::Series");
  b->add_member(0, "values", f->create_sequence_builder(f->create_uint32_type(), 8)->build());
  xt::DynamicType_ptr type = b->build();
  xt::DynamicData_ptr data(xt::DynamicDataFactory::get_instance()->create_data(type));
  xt::DynamicData* values = data->loan_value(0);
  ASSERT_NE(values, nullptr);
  for (std::uint32_t v : {5u, 6u, 7u}) {
    xt::MemberId id;
    ASSERT_EQ(values->insert_uint32_value(v, id),
              eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  }
  data->return_loaned_value(values);
  EXPECT_EQ(field_text(*data, type, "values.2"), "7");
  const auto header = csv_header(type, {false, 8});
  const auto row = csv_row(*data, type, {false, 8});
  ASSERT_EQ(header.size(), row.size());
  const auto size_col = std::find(header.begin(), header.end(), "values.size");
  ASSERT_NE(size_col, header.end());
  EXPECT_EQ(row[static_cast<std::size_t>(size_col - header.begin())], "3");
  EXPECT_NE(to_text(*data, type).find("values: [5, 6, 7]"), std::string::npos)
      << to_text(*data, type);
  EXPECT_NE(to_text(*data, type, {false, 2}).find("values: [5, 6, … (3 items)]"), std::string::npos)
      << to_text(*data, type, {false, 2});
  EXPECT_THROW(field_text(*data, type, "values.3"), std::invalid_argument);
}

TEST(Decoder, RejectsTruncatedBytesWithAMessage) {
  auto type = generated("bcnav::msg::LaserScan");
  auto scan = make_scan();
  auto bytes = serialize<msg::LaserScanPubSubType>(scan);
  bytes.resize(100);
  EXPECT_THROW(Decoder(type).decode(bytes), DecodeError);
  EXPECT_THROW(Decoder(type).decode(std::vector<std::uint8_t>{0, 1}), DecodeError);
}

EndpointInfo endpoint(EndpointKind kind) {
  EndpointInfo e;
  e.kind = kind;
  e.topic = "t";
  e.type_name = "T";
  e.qos.reliability = dds::RELIABLE_RELIABILITY_QOS;
  return e;
}

bool has(const std::vector<QosMismatch>& v, const std::string& policy) {
  return std::any_of(v.begin(), v.end(), [&](const QosMismatch& m) { return m.policy == policy; });
}

TEST(QosMatch, ClassifiesEachPolicy) {
  auto w = endpoint(EndpointKind::kWriter);
  auto r = endpoint(EndpointKind::kReader);
  EXPECT_TRUE(find_mismatches(w, r).empty());
  w.qos.reliability = dds::BEST_EFFORT_RELIABILITY_QOS;
  EXPECT_TRUE(has(find_mismatches(w, r), "reliability"));
  r.qos.reliability = dds::BEST_EFFORT_RELIABILITY_QOS;
  EXPECT_TRUE(find_mismatches(w, r).empty());
  r.qos.durability = dds::TRANSIENT_LOCAL_DURABILITY_QOS;
  EXPECT_TRUE(has(find_mismatches(w, r), "durability"));
  w.qos.durability = dds::TRANSIENT_LOCAL_DURABILITY_QOS;
  r.qos.ownership = dds::EXCLUSIVE_OWNERSHIP_QOS;
  EXPECT_TRUE(has(find_mismatches(w, r), "ownership"));
  r.qos.ownership = dds::SHARED_OWNERSHIP_QOS;
  r.qos.deadline = eprosima::fastrtps::Duration_t(0, 100'000'000);
  EXPECT_TRUE(has(find_mismatches(w, r), "deadline"));  // writer: infinite period
  w.qos.deadline = eprosima::fastrtps::Duration_t(0, 50'000'000);
  EXPECT_TRUE(find_mismatches(w, r).empty());
  r.qos.liveliness = dds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
  EXPECT_TRUE(has(find_mismatches(w, r), "liveliness"));
  r.qos.liveliness = dds::AUTOMATIC_LIVELINESS_QOS;
  w.qos.partitions = {"a"};
  EXPECT_TRUE(has(find_mismatches(w, r), "partition"));
  r.qos.partitions = {"a*"};
  EXPECT_TRUE(find_mismatches(w, r).empty());
  r.type_name = "U";
  const auto m = find_mismatches(w, r);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].policy, "type_name");
}

TEST(QosMatch, TopicPairsNameTheEndpoints) {
  TopicInfo t;
  auto w = endpoint(EndpointKind::kWriter);
  w.qos.reliability = dds::BEST_EFFORT_RELIABILITY_QOS;
  auto r1 = endpoint(EndpointKind::kReader);
  auto r2 = endpoint(EndpointKind::kReader);
  r2.qos.reliability = dds::BEST_EFFORT_RELIABILITY_QOS;
  r1.participant_name = "strict";
  t.writers = {w};
  t.readers = {r1, r2};
  const auto pairs = find_mismatches(t);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0].reader.participant_name, "strict");
}

}  // namespace
}  // namespace bcnav::tools::introspect
