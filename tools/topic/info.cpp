// bcnav-topic info: a topic's type (name, where its definition came from, IDL), every endpoint
// with its QoS, and every writer/reader pair that does not match, with the policy to blame.
#include <iostream>

#include "tools/introspect/idl_writer.hpp"
#include "tools/introspect/qos_match.hpp"
#include "tools/topic/common.hpp"

namespace bcnav::tools::topic {

namespace {
void print_endpoint(const introspect::EndpointInfo& e) {
  std::cout << "  " << (e.kind == introspect::EndpointKind::kWriter ? "writer " : "reader ")
            << introspect::to_string(e.guid) << "  participant '" << e.participant_name
            << "'  type " << e.type_name << (e.keyed ? " (keyed)" : "")
            << "\n    qos: " << introspect::describe(e.qos) << '\n';
}
}  // namespace

int run_info(const CommonOptions& o, const std::string& topic_name) {
  introspect::IntrospectionParticipant p(o.domain, "bcnav-topic", o.secure_dir, "inspector");
  // A topic with readers only is still worth describing.
  const auto deadline = std::chrono::steady_clock::now() + to_ms(o.timeout_s);
  std::optional<introspect::TopicInfo> topic;
  while (!hal::stop_requested() && std::chrono::steady_clock::now() < deadline) {
    if ((topic = p.graph().topic(topic_name)) && !topic->writers.empty()) break;
    sleep_unless_stopped(std::chrono::milliseconds(50));
  }
  if (!topic) {
    throw UserError("topic '" + topic_name + "' not found on domain " + std::to_string(o.domain) +
                    " within " + std::to_string(o.timeout_s).substr(0, 4) + " s");
  }
  p.graph().wait_until_settled(std::chrono::milliseconds(500), std::chrono::milliseconds(2000));
  topic = p.graph().topic(topic_name);
  std::cout << "topic: " << topic->name << '\n';
  for (const auto& type_name : topic->type_names) {
    std::cout << "type: " << type_name << '\n';
    const auto resolved = p.types().resolve(type_name, to_ms(o.timeout_s));
    if (!resolved) {
      std::cout << "type source: none (not resolved within " << o.timeout_s << " s)\n";
      continue;
    }
    std::cout << "type source: " << introspect::to_string(resolved->source) << '\n';
    try {
      std::cout << "idl:\n" << introspect::to_idl(resolved->type);
    } catch (const std::exception& e) {
      std::cout << "idl: unavailable: " << e.what() << '\n';
    }
  }
  std::cout << "publishers: " << topic->writers.size() << '\n';
  for (const auto& w : topic->writers) print_endpoint(w);
  std::cout << "subscribers: " << topic->readers.size() << '\n';
  for (const auto& r : topic->readers) print_endpoint(r);
  const auto mismatches = introspect::find_mismatches(*topic);
  std::cout << "qos mismatches: " << mismatches.size() << '\n';
  for (const auto& m : mismatches) {
    std::cout << "  writer " << introspect::to_string(m.writer.guid) << " ('"
              << m.writer.participant_name << "') x reader " << introspect::to_string(m.reader.guid)
              << " ('" << m.reader.participant_name << "'):\n";
    for (const auto& r : m.reasons) std::cout << "    " << r.policy << ": " << r.detail << '\n';
  }
  return 0;
}

}  // namespace bcnav::tools::topic
