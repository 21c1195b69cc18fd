// The strict YAML field reader (world/yaml_fields.hpp) on its own: typed reads, checked maps,
// list paths and lines, and refusals that name the file, the line and the field. The world
// schema's messages are test_world_loader.cpp's.
#include <gtest/gtest.h>

#include <string>

#include "sim_backend/world/world_loader.hpp"
#include "sim_backend/world/yaml_fields.hpp"

namespace bcnav::sim {
namespace {

// The error text of `read`, or "" when it does not fail.
template <class Fn>
std::string error_of(Fn&& read) {
  try {
    read();
  } catch (const WorldError& e) {
    return e.what();
  }
  return "";
}

const char* kDoc =
    "size: 2.5\n"              // 1
    "count: 7\n"               // 2
    "label: hello\n"           // 3
    "flag: true\n"             // 4
    "where: [1, -2]\n"         // 5
    "colour: [10, 20, 300]\n"  // 6
    "items:\n"                 // 7
    "  - {a: 1}\n"             // 8
    "  - {a: 2, hieght: 3}\n"  // 9
    "empty:\n";                // 10

TEST(YamlFields, ReadsTypedFieldsWithPathsAndLines) {
  const YamlReader r("f.yaml");
  const YamlField top = r.document(kDoc);
  EXPECT_EQ(top.path, "");
  EXPECT_EQ(top.line, 1);
  const YamlReader::Map m(r, top,
                          {"size", "count", "label", "flag", "where", "colour", "items", "empty"});
  EXPECT_DOUBLE_EQ(r.number(m.need("size")), 2.5);
  EXPECT_EQ(r.integer(m.need("count"), 0, 10), 7);
  EXPECT_EQ(r.string(m.need("label")), "hello");
  EXPECT_TRUE(r.boolean(m.need("flag")));
  EXPECT_EQ(r.point(m.need("where")), Eigen::Vector2d(1.0, -2.0));
  EXPECT_FALSE(m.get("missing").has_value());

  const auto items = r.list(m.need("items"));
  ASSERT_EQ(items.size(), 2u);
  EXPECT_EQ(items[1].path, "items[1]");
  EXPECT_EQ(items[1].line, 9);
  const YamlField empty = m.need("empty");  // no value: reported on the key's line
  EXPECT_EQ(empty.line, 10);
  EXPECT_EQ(describe_yaml(empty.node), "nothing");
}

TEST(YamlFields, RefusalsNameFileLineAndField) {
  const YamlReader r("f.yaml");
  const YamlField top = r.document(kDoc);
  const YamlReader::Map m(r, top,
                          {"size", "count", "label", "flag", "where", "colour", "items", "empty"});
  EXPECT_EQ(error_of([&] { (void)r.integer(m.need("count"), 0, 5); }),
            "f.yaml:2: count: must be an integer from 0 to 5, got 7");
  EXPECT_EQ(error_of([&] { (void)r.number(m.need("label")); }),
            "f.yaml:3: label: expected a finite number, got 'hello'");
  EXPECT_EQ(error_of([&] { (void)r.vec3(m.need("where")); }),
            "f.yaml:5: where: expected a list of 3 numbers, got a list of 2");
  EXPECT_EQ(error_of([&] { (void)r.color(m.need("colour")); }),
            "f.yaml:6: colour[2]: must be an integer from 0 to 255, got 300");
  const auto items = r.list(m.need("items"));
  EXPECT_EQ(error_of([&] {
              (void)YamlReader::Map(r, items[0], {"a", "b"}).need("b");
            }),
            "f.yaml:8: items[0]: missing 'b'");
  EXPECT_EQ(error_of([&] {
              const YamlReader::Map im(r, items[1], {"a", "height"});
            }),
            "f.yaml:9: unknown key 'hieght' in items[1] (did you mean 'height'?)");
  EXPECT_EQ(error_of([&] {
              const YamlReader::Map im(r, items[1], {"a", "b"});
            }),
            "f.yaml:9: unknown key 'hieght' in items[1] (allowed: a, b)");
  const std::string syntax = error_of([&] { (void)r.document("a: 1\nb: [\n"); });
  EXPECT_EQ(syntax.rfind("f.yaml:", 0), 0u) << syntax;
  EXPECT_NE(syntax.find(": YAML syntax error: "), std::string::npos) << syntax;
  const YamlField twice = r.document("m:\n  k: 1\n  k: 2\n");
  EXPECT_EQ(error_of([&] {
              const YamlReader::Map tm(r, twice, {"m"});
              const YamlReader::Map inner(r, tm.need("m"), {"k"});
            }),
            "f.yaml:3: m: key 'k' given twice (first on line 2)");
}

TEST(YamlFields, CommaSeparated) {
  EXPECT_EQ(comma_separated({}), "");
  EXPECT_EQ(comma_separated({"a", "b", "c"}), "a, b, c");
}

}  // namespace
}  // namespace bcnav::sim
