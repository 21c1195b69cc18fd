// to_idl: a self-contained OMG IDL text of a DynamicType and every type it uses, dependencies
// first, each definition inside its modules, with @final/@appendable/@mutable as the type says.
// Written for @foxglove/omgidl-parser (the MCAP "omgidl" schema encoding): IDL 4 integer names
// (int32, uint8 ...), scoped names for nested types, arrays as `float ranges_m[1440]`, bounded
// `string<16>` and `sequence<T, 8>`.
#pragma once

#include <fastrtps/types/DynamicTypePtr.h>

#include <string>

namespace bcnav::tools::introspect {

// Throws std::invalid_argument naming the type and member for a kind IDL output does not
// cover here (maps, bitsets, bitmasks, wide strings are written; float128 as long double).
std::string to_idl(const eprosima::fastrtps::types::DynamicType_ptr& type);

// The IDL spelling of a member type (for messages and tests): "float", "string<16>",
// "sequence<bcnav::msg::StageTiming, 8>", "bcnav::msg::SampleHeader".
std::string idl_type_name(const eprosima::fastrtps::types::DynamicType_ptr& type);

}  // namespace bcnav::tools::introspect
