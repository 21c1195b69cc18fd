// bcnav-replay: recorded runs again. Command line only; each subcommand is its own file.
//   info FILE                 what a recording holds (commands.hpp: run_info)
//   dds FILE [...]            its sensor topics republished with the recorded timing
//   dds FILE --lockstep       the simulation's side of lockstep for an unchanged controller
#include <CLI/CLI.hpp>
#include <sstream>

#include "hal/common/stop_signal.hpp"
#include "idl/wire/participant.hpp"
#include "tools/replay/commands.hpp"
#include "tools/replay/republisher.hpp"

int main(int argc, char** argv) {
  using namespace bcnav::tools::replay;
  CLI::App app{
      "bcnav-replay: recorded bcnav runs (MCAP) - inspect them, republish them over DDS, "
      "or replay a lockstep run to a controller and compare its drive commands"};
  app.require_subcommand(1);

  std::string info_path;
  CLI::App* info = app.add_subcommand("info", "topics, counts, time span, chunks and damage");
  info->add_option("FILE", info_path, "the recording")->required();

  TimedOptions timed;
  LockstepOptions lockstep;
  bool use_lockstep = false;
  std::string topics = "scan,camera,pose,contact,clock";
  CLI::App* dds = app.add_subcommand("dds", "publish the recording over DDS");
  dds->add_option("FILE", timed.path, "the recording")->required();
  dds->add_option("--domain", timed.domain, "DDS domain id")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  std::string clock = "log";
  dds->add_option("--clock", clock,
                  "the recorded timing: log (when the recorder received each sample) or stamp "
                  "(the samples' own stamps: simulation time for a lockstep run)")
      ->check(CLI::IsMember({"log", "stamp"}))
      ->capture_default_str();
  dds->add_option("--rate", timed.rate, "speed factor on the recorded timing")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  dds->add_flag("--loop", timed.loop, "start again at the end");
  dds->add_option("--start", timed.start_s, "seconds into the recording to start at")
      ->check(CLI::NonNegativeNumber);
  dds->add_option("--end", timed.end_s, "seconds into the recording to stop at (0 = the end)")
      ->check(CLI::NonNegativeNumber);
  dds->add_option("--topics", topics,
                  "topics to publish (the controller's own drive, activations and status only "
                  "when named)")
      ->capture_default_str();
  dds->add_flag("--lockstep", use_lockstep,
                "be the simulation for bcnav-controller --clock lockstep: tick by tick, waiting "
                "for each answer; compares the commands (exit 3 on a divergence)");
  dds->add_option("--min-readers", timed.min_readers,
                  "timed: wait (up to --reader-wait s) until every topic has this many readers")
      ->capture_default_str();
  dds->add_option("--reader-wait", timed.reader_wait_s, "timed: seconds to wait for --min-readers")
      ->capture_default_str();
  dds->add_option("--peer-wait", lockstep.peer_wait_s, "lockstep: seconds to wait for a controller")
      ->capture_default_str();
  dds->add_option("--resend-after", lockstep.resend_after_s,
                  "lockstep: seconds before an unanswered tick is published again")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  dds->add_option("--answer-timeout", lockstep.answer_timeout_s,
                  "lockstep: seconds without an answer before giving up")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();

  dds->add_option("--secure", timed.secure_dir,
                  "DDS-Security folder (tools/make-secure-dir.sh): authenticate as the sim "
                  "identity (it plays the simulation's side)");

  CLI11_PARSE(app, argc, argv);
  bcnav::hal::install_stop_signals();

  if (info->parsed()) return run_info(info_path);
  bcnav::wire::warn_if_insecure("bcnav-replay", timed.secure_dir, timed.domain);

  std::stringstream list(topics);
  std::string name;
  while (std::getline(list, name, ',')) {
    const auto id = parse_topic(name);
    if (!id) {
      std::fprintf(stderr, "bcnav-replay: --topics: unknown topic '%s'\n", name.c_str());
      return 1;
    }
    timed.topics.push_back(*id);
  }
  timed.clock = *bcnav::hal::replay::parse_replay_clock(clock);  // checked by IsMember above
  if (use_lockstep) {
    lockstep.path = timed.path;
    lockstep.domain = timed.domain;
    lockstep.secure_dir = timed.secure_dir;
    return run_lockstep(lockstep, bcnav::hal::stop_flag());
  }
  return run_timed(timed, bcnav::hal::stop_flag());
}
