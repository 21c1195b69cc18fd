// Readable text, one field, and CSV of DynamicData (for bcnav-topic echo and tests).
//
// Abbreviation: unless `full`, arrays and sequences show their first `max_items` elements and
// "… (N items)"; CSV columns come from the type, not the sample, so every row of a topic has
// the same columns: an array has one column per element when full, else its first max_items;
// a sequence has a `.size` column plus one per element up to its bound (full) or max_items.
#pragma once

#include <fastrtps/types/DynamicData.h>
#include <fastrtps/types/DynamicTypePtr.h>

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace bcnav::tools::introspect {

struct PrintOptions {
  bool full = false;
  std::size_t max_items = 8;
};

// Nested fields indented by two spaces per level, one "name: value" per line.
std::string to_text(const eprosima::fastrtps::types::DynamicData& data,
                    const eprosima::fastrtps::types::DynamicType_ptr& type,
                    const PrintOptions& options = {});

// The value at `path` ("header.seq", "ranges_m.3", "stages.0.name"): a leaf's value alone, or a
// subtree as to_text. Throws std::invalid_argument naming the path component and the type
// when it does not exist (unknown member, index out of range, index into a non-list).
std::string field_text(const eprosima::fastrtps::types::DynamicData& data,
                       const eprosima::fastrtps::types::DynamicType_ptr& type,
                       const std::string& path, const PrintOptions& options = {});

std::vector<std::string> csv_header(const eprosima::fastrtps::types::DynamicType_ptr& type,
                                    const PrintOptions& options = {});
std::vector<std::string> csv_row(const eprosima::fastrtps::types::DynamicData& data,
                                 const eprosima::fastrtps::types::DynamicType_ptr& type,
                                 const PrintOptions& options = {});
// Cells joined with commas, quoted per RFC 4180 when they contain a comma, quote or newline.
std::string csv_line(const std::vector<std::string>& cells);

}  // namespace bcnav::tools::introspect
