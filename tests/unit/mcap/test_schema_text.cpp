// The embedded "omgidl" schema text of every topic type is self-contained: its own struct and
// SampleHeader each defined exactly once, no #include left.
#include <gtest/gtest.h>

#include "idl/wire/schema_text.hpp"
#include "idl/wire/topics.hpp"

namespace bcnav::wire {
namespace {

std::size_t count(std::string_view text, std::string_view what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string_view::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(McapSchemaText, EveryTopicTypeIsSelfContained) {
  for (const TopicSpec& t : kTopics) {
    SCOPED_TRACE(std::string(t.type_name));
    const auto text = omgidl_schema(t.type_name);
    ASSERT_TRUE(text.has_value());
    const std::string name(t.type_name.substr(t.type_name.rfind(':') + 1));
    EXPECT_EQ(count(*text, "struct " + name + " {"), 1u);
    EXPECT_EQ(count(*text, "struct SampleHeader {"), 1u);
    EXPECT_EQ(count(*text, "#include"), 0u);
    // Dependencies first: SampleHeader is defined before the type that uses it.
    if (name != "SampleHeader") {
      EXPECT_LT(text->find("struct SampleHeader {"), text->find("struct " + name + " {"));
    }
  }
}

TEST(McapSchemaText, StatusKeepsItsStringsAndArrays) {
  const auto text = omgidl_schema("bcnav::msg::ControllerStatus");
  ASSERT_TRUE(text.has_value());
  EXPECT_EQ(count(*text, "struct SampleHeader {"), 1u);
  EXPECT_EQ(count(*text, "string<128> stage_names;"), 1u);
  EXPECT_EQ(count(*text, "double stage_mean_us[8];"), 1u);
}

TEST(McapSchemaText, UnknownTypeHasNoSchema) {
  EXPECT_FALSE(omgidl_schema("bcnav::msg::NoSuchType"));
  EXPECT_FALSE(omgidl_schema("LaserScan"));
}

}  // namespace
}  // namespace bcnav::wire
