// bcnav-topic: inspect a bcnav DDS domain without ROS — list, echo, hz, bw, info. Types are
// resolved at run time (TypeLookup first), so topics of types this program was not built with
// work too.
#include <CLI/CLI.hpp>
#include <iostream>

#include "idl/wire/endpoints.hpp"
#include "tools/topic/common.hpp"

namespace {

// `bcnav-topic roles`: what each DDS-Security identity may publish and subscribe to, one
// "identity publish|subscribe topic" line each (tools/make-secure-dir.sh writes the
// permissions documents from it).
int print_roles() {
  for (const bcnav::wire::SecurityRole& role : bcnav::wire::security_roles()) {
    for (bcnav::wire::TopicId id : role.publishes) {
      std::cout << role.identity << " publish " << bcnav::wire::spec(id).name << '\n';
    }
    for (bcnav::wire::TopicId id : role.subscribes) {
      std::cout << role.identity << " subscribe " << bcnav::wire::spec(id).name << '\n';
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace bcnav::tools::topic;
  CLI::App app{"bcnav-topic: list, echo, hz, bw and info of the topics on a DDS domain"};
  app.require_subcommand(1);
  CommonOptions o;
  auto common = [&](CLI::App* sub, bool with_duration) {
    sub->add_option("--domain", o.domain, "DDS domain id")->check(CLI::Range(0, 232));
    sub->add_option("--timeout", o.timeout_s, "seconds to wait for discovery and types")
        ->check(CLI::Range(0.0, 3600.0));
    sub->add_option("--secure", o.secure_dir,
                    "DDS-Security folder (tools/make-secure-dir.sh): authenticate as the "
                    "read-only inspector identity");
    if (with_duration) {
      sub->add_option("--duration", o.duration_s, "stop after this many seconds (0: on a signal)")
          ->check(CLI::Range(0.0, 1e9));
    }
  };
  std::string topic;
  bool once = false, full = false, csv = false;
  std::string field;
  long count = 0;
  std::size_t window = 100;

  auto* list = app.add_subcommand("list", "topics with type, publishers, subscribers, offered QoS");
  common(list, false);
  auto* echo = app.add_subcommand("echo", "print decoded samples");
  common(echo, true);
  echo->add_option("topic", topic, "topic name")->required();
  echo->add_flag("--once", once, "print one sample and exit");
  echo->add_flag("--full", full, "print arrays and sequences in full");
  echo->add_option("--field", field, "print one field, dotted path (header.seq, ranges_m.3)");
  echo->add_flag("--csv", csv, "CSV: a header row of dotted leaf paths, one row per sample");
  echo->add_option("--count", count, "exit after N samples")->check(CLI::PositiveNumber);
  auto* hz = app.add_subcommand("hz", "arrival rate and period statistics");
  common(hz, true);
  hz->add_option("topic", topic, "topic name")->required();
  hz->add_option("--window", window, "samples in the sliding window")->check(CLI::Range(2, 100000));
  auto* bw = app.add_subcommand("bw", "bandwidth and sample size statistics");
  common(bw, true);
  bw->add_option("topic", topic, "topic name")->required();
  bw->add_option("--window", window, "samples in the sliding window")->check(CLI::Range(2, 100000));
  auto* info = app.add_subcommand("info", "type, IDL, endpoints with QoS, QoS mismatches");
  common(info, false);
  info->add_option("topic", topic, "topic name")->required();
  auto* roles = app.add_subcommand(
      "roles", "what each DDS-Security identity may publish and subscribe to (permissions)");

  CLI11_PARSE(app, argc, argv);
  if (*roles) return print_roles();
  bcnav::wire::warn_if_insecure("bcnav-topic", o.secure_dir, o.domain);
  bcnav::hal::install_stop_signals();
  try {
    if (*list) return run_list(o);
    if (*echo) return run_echo(o, topic, once, full, field, csv, count);
    if (*hz) return run_hz(o, topic, window, false);
    if (*bw) return run_hz(o, topic, window, true);
    if (*info) return run_info(o, topic);
  } catch (const UserError& e) {
    std::cerr << "bcnav-topic: " << e.what() << '\n';
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "bcnav-topic: error: " << e.what() << '\n';
    return 2;
  }
  return 0;
}
