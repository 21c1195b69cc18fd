// The tests' side of running bcnav's programs: where they are, a DDS domain of the test's own,
// a child process (tools/common's Child, as bcnav-experiment runs them) and reading its output.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <csignal>  // what the tests use with a child: signal numbers, sleeps, input files
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "common/child.hpp"
#include "support/temp_files.hpp"

namespace bcnav::test {

// Where the project's binaries are: CTest sets BCNAV_BIN_DIR.
std::string bin_dir();

// A DDS domain no other test or experiment on this machine is using, claimed in
// tools::kTestDomains and held until the process exits; each call claims another one. The
// search starts at a point spread by this process's pid and `offset`, so that test after test
// does not take the lowest free domain, the one the previous test's participants were last on.
int test_domain(int offset = 0);

// The whole file ("" if it cannot be read).
std::string read_file(const std::string& path);

// Polls the file `log` (a child's output) until it contains every one of `needles`; false on
// timeout.
bool log_shows(const std::string& log, const std::vector<std::string>& needles,
               std::chrono::milliseconds timeout);

// Reads an integer field `"key": N` from a flat JSON text (bcnav-sim --stats); -1 if absent.
long long json_int(const std::string& json, const std::string& key);

// One of bcnav's programs as a child of the test. Destroyed while still running, it is killed
// and reaped: a failed assertion never leaves a process behind.
class ChildProcess {
 public:
  // Starts `program` (a name in bin_dir()) with `args`, in the test's folder (temp_dir());
  // stdout and stderr go to `log_path`. Throws std::runtime_error when it cannot be started.
  ChildProcess(const std::string& program, const std::vector<std::string>& args,
               const std::string& log_path);

  pid_t pid() const { return child_.pid(); }
  void signal(int sig) { child_.signal(sig); }
  // Exit code, or -signal if killed by one; nullopt when still running after `timeout`.
  std::optional<int> wait(std::chrono::milliseconds timeout);

 private:
  tools::Child child_;
};

}  // namespace bcnav::test
