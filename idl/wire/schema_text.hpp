// The OMG IDL text of each bcnav wire type, self-contained (its #include "X.idl" lines replaced
// by the included files, each once, dependencies first) as MCAP's "omgidl" schema encoding
// requires. Generated at build time from idl/*.idl by wire/schema_text.cmake, so it is always
// the IDL the types were compiled from.
#pragma once

#include <optional>
#include <string_view>

namespace bcnav::wire {

// For a fully qualified type name of the topic table, e.g. "bcnav::msg::LaserScan"; nullopt
// for any other name.
std::optional<std::string_view> omgidl_schema(std::string_view type_name);

}  // namespace bcnav::wire
