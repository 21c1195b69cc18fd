// QoS compatibility rules (see qos_match.hpp). The request/offered order of each policy is the
// DDS specification's (section 2.2.3): the writer must offer at least what the reader requests.
#include "tools/introspect/qos_match.hpp"

#include <fnmatch.h>

#include <algorithm>

namespace bcnav::tools::introspect {

namespace {

int durability_rank(dds::DurabilityQosPolicyKind k) {
  switch (k) {
    case dds::VOLATILE_DURABILITY_QOS:
      return 0;
    case dds::TRANSIENT_LOCAL_DURABILITY_QOS:
      return 1;
    case dds::TRANSIENT_DURABILITY_QOS:
      return 2;
    case dds::PERSISTENT_DURABILITY_QOS:
      return 3;
  }
  return 0;
}

int liveliness_rank(dds::LivelinessQosPolicyKind k) {
  switch (k) {
    case dds::AUTOMATIC_LIVELINESS_QOS:
      return 0;
    case dds::MANUAL_BY_PARTICIPANT_LIVELINESS_QOS:
      return 1;
    case dds::MANUAL_BY_TOPIC_LIVELINESS_QOS:
      return 2;
  }
  return 0;
}

// An empty partition list is the default partition "". Names may be fnmatch patterns on
// either side (never both, as in Fast DDS).
bool partitions_match(std::vector<std::string> w, std::vector<std::string> r) {
  if (w.empty()) w.push_back("");
  if (r.empty()) r.push_back("");
  for (const auto& a : w) {
    for (const auto& b : r) {
      if (a == b || fnmatch(a.c_str(), b.c_str(), 0) == 0 ||
          fnmatch(b.c_str(), a.c_str(), 0) == 0) {
        return true;
      }
    }
  }
  return false;
}

std::string join(const std::vector<std::string>& v) {
  if (v.empty()) return "(default)";
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ",") + (s.empty() ? std::string("\"\"") : s);
  return out;
}

std::string rep_name(dds::DataRepresentationId_t r) {
  return r == dds::XCDR2_DATA_REPRESENTATION ? "XCDR2"
         : r == dds::XML_DATA_REPRESENTATION ? "XML"
                                             : "XCDR1";
}

}  // namespace

std::vector<QosMismatch> find_mismatches(const EndpointInfo& w, const EndpointInfo& r) {
  std::vector<QosMismatch> out;
  const auto offers = [](const std::string& a, const std::string& b) {
    return "writer offers " + a + ", reader requests " + b;
  };
  if (w.type_name != r.type_name) {
    out.push_back(
        {"type_name", "writer type '" + w.type_name + "', reader type '" + r.type_name + "'"});
  }
  if (w.keyed != r.keyed) {
    out.push_back({"topic_kind", std::string("writer is ") + (w.keyed ? "WITH_KEY" : "NO_KEY") +
                                     ", reader is " + (r.keyed ? "WITH_KEY" : "NO_KEY")});
  }
  if (w.qos.reliability == dds::BEST_EFFORT_RELIABILITY_QOS &&
      r.qos.reliability == dds::RELIABLE_RELIABILITY_QOS) {
    out.push_back({"reliability", offers("BEST_EFFORT", "RELIABLE")});
  }
  if (durability_rank(w.qos.durability) < durability_rank(r.qos.durability)) {
    out.push_back({"durability", offers(to_string(w.qos.durability), to_string(r.qos.durability))});
  }
  if (w.qos.ownership != r.qos.ownership) {
    out.push_back({"ownership", offers(to_string(w.qos.ownership), to_string(r.qos.ownership))});
  }
  if (w.qos.deadline > r.qos.deadline) {
    out.push_back({"deadline", "writer offers a period of " + to_string(w.qos.deadline) +
                                   ", reader requests " + to_string(r.qos.deadline)});
  }
  if (liveliness_rank(w.qos.liveliness) < liveliness_rank(r.qos.liveliness)) {
    out.push_back({"liveliness", offers(to_string(w.qos.liveliness), to_string(r.qos.liveliness))});
  } else if (w.qos.liveliness_lease > r.qos.liveliness_lease) {
    out.push_back({"liveliness", "writer offers a lease of " + to_string(w.qos.liveliness_lease) +
                                     ", reader requests " + to_string(r.qos.liveliness_lease)});
  }
  if (!partitions_match(w.qos.partitions, r.qos.partitions)) {
    out.push_back({"partition", "writer partitions " + join(w.qos.partitions) +
                                    ", reader partitions " + join(r.qos.partitions)});
  }
  // Not announced means XCDR1 on either side.
  const dds::DataRepresentationId_t wrep =
      w.qos.representations.empty() ? dds::XCDR_DATA_REPRESENTATION : w.qos.representations.front();
  auto rreps = r.qos.representations;
  if (rreps.empty()) rreps.push_back(dds::XCDR_DATA_REPRESENTATION);
  if (std::find(rreps.begin(), rreps.end(), wrep) == rreps.end()) {
    out.push_back(
        {"data_representation", "writer uses " + rep_name(wrep) + ", reader does not accept it"});
  }
  return out;
}

std::vector<PairMismatch> find_mismatches(const TopicInfo& topic) {
  std::vector<PairMismatch> out;
  for (const auto& w : topic.writers) {
    for (const auto& r : topic.readers) {
      auto reasons = find_mismatches(w, r);
      if (!reasons.empty()) out.push_back({w, r, std::move(reasons)});
    }
  }
  return out;
}

}  // namespace bcnav::tools::introspect
