// Lookup of the generated schema table (schema_text.inc, written by wire/schema_text.cmake).
#include "idl/wire/schema_text.hpp"

namespace bcnav::wire {

namespace {

struct SchemaText {
  std::string_view type_name;
  std::string_view idl;
};

constexpr SchemaText kSchemas[] = {
#include "schema_text.inc"
};

}  // namespace

std::optional<std::string_view> omgidl_schema(std::string_view type_name) {
  for (const SchemaText& s : kSchemas)
    if (s.type_name == type_name) return s.idl;
  return std::nullopt;
}

}  // namespace bcnav::wire
