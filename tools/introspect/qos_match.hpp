// Why a reader and a writer of one topic do not match: the DDS request/offered rules (and Fast
// DDS's type name and topic kind checks) applied to the QoS both announced in discovery.
#pragma once

#include <string>
#include <vector>

#include "tools/introspect/graph.hpp"

namespace bcnav::tools::introspect {

struct QosMismatch {
  std::string policy;  // "reliability", "durability", "ownership", "deadline", "liveliness",
                       // "partition", "type_name", "topic_kind", "data_representation"
  std::string detail;  // "writer offers BEST_EFFORT, reader requests RELIABLE"
};

// Every rule that keeps `reader` from matching `writer` (empty: they match).
std::vector<QosMismatch> find_mismatches(const EndpointInfo& writer, const EndpointInfo& reader);

struct PairMismatch {
  EndpointInfo writer;
  EndpointInfo reader;
  std::vector<QosMismatch> reasons;
};

// Every writer/reader pair of the topic that does not match, with the reasons.
std::vector<PairMismatch> find_mismatches(const TopicInfo& topic);

}  // namespace bcnav::tools::introspect
