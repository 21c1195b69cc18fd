// What every bcnav-topic subcommand shares: options, the stop flag (SIGINT/SIGTERM and
// --duration), and waiting for a topic with a clear error when it does not show up.
#pragma once

#include <atomic>
#include <chrono>
#include <optional>
#include <stdexcept>
#include <string>

#include "hal/common/stop_signal.hpp"
#include "tools/introspect/participant.hpp"

namespace bcnav::tools::topic {

struct CommonOptions {
  int domain = 0;
  double timeout_s = 3.0;    // discovery and type resolution wait
  double duration_s = 0.0;   // echo/hz/bw: stop after this long; 0 = until a signal
  std::string secure_dir{};  // --secure: DDS-Security as the read-only "inspector" identity
};

// An error the user caused or can fix: printed as "bcnav-topic: <what>", exit code 1.
class UserError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Sleeps up to `d`, waking early on a signal; false once stopping was requested.
bool sleep_unless_stopped(std::chrono::milliseconds d);
bool sleep_until_unless_stopped(std::chrono::steady_clock::time_point until);

std::chrono::milliseconds to_ms(double seconds);

// Waits for a writer of `name` (throws UserError naming topic, domain and timeout).
introspect::TopicInfo wait_for_topic(introspect::IntrospectionParticipant& p,
                                     const std::string& name, const CommonOptions& o);

int run_list(const CommonOptions& o);
int run_echo(const CommonOptions& o, const std::string& topic, bool once, bool full,
             const std::string& field, bool csv, long count);
int run_hz(const CommonOptions& o, const std::string& topic, std::size_t window, bool bandwidth);
int run_info(const CommonOptions& o, const std::string& topic);

}  // namespace bcnav::tools::topic
