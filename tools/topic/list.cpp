// bcnav-topic list: every topic on the domain with its type, publisher and subscriber counts
// and the QoS its writers offer, all from discovery.
#include <iostream>
#include <set>

#include "tools/topic/common.hpp"

namespace bcnav::tools::topic {

int run_list(const CommonOptions& o) {
  introspect::IntrospectionParticipant p(o.domain, "bcnav-topic", o.secure_dir, "inspector");
  if (!p.graph().wait_for_topics(to_ms(o.timeout_s))) {
    throw UserError("no topics found on domain " + std::to_string(o.domain) + " within " +
                    std::to_string(o.timeout_s).substr(0, 4) + " s");
  }
  // Discovery trickles in: wait until nothing new arrived for a moment (bounded by --timeout).
  p.graph().wait_until_settled(std::chrono::milliseconds(700), to_ms(o.timeout_s));
  for (const auto& t : p.graph().snapshot()) {
    std::string types;
    for (const auto& n : t.type_names) types += (types.empty() ? "" : " | ") + n;
    std::cout << t.name << "  [" << types << "]  publishers: " << t.writers.size()
              << "  subscribers: " << t.readers.size() << '\n';
    std::set<std::string> offered;
    for (const auto& w : t.writers) offered.insert(introspect::describe(w.qos));
    for (const auto& q : offered) std::cout << "    offered: " << q << '\n';
  }
  return 0;
}

}  // namespace bcnav::tools::topic
