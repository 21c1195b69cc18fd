// The tests' side of running bcnav's programs: where they are, a DDS domain of the test's own,
// starting one as a tools::Child (the child process bcnav-experiment runs them with, from
// tools/common) and reading what it writes.
#pragma once

#include <chrono>
#include <csignal>  // what the tests use with a child: signal numbers, sleeps, input files
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/temp_files.hpp"
#include "tools/common/child.hpp"

namespace bcnav::test {

// Where the project's binaries are: CTest sets BCNAV_BIN_DIR.
std::string bin_dir();

// A DDS domain no other test or experiment on this machine is using, claimed in
// tools::kTestDomains and held until the process exits; each call claims another one. The
// search starts at a point spread by this process's pid and `offset`, so that test after test
// does not take the lowest free domain, the one the previous test's participants were last on.
int test_domain(int offset = 0);

// Starts `program` (a name in bin_dir()) with `args`, in the test's folder (temp_dir()); stdout
// and stderr go to `log_path`. Throws std::runtime_error when it cannot be started, naming the
// program when it is not built. Destroyed while still running, the child is killed and reaped:
// a failed assertion never leaves a process behind.
tools::Child start_program(const std::string& program, const std::vector<std::string>& args,
                           const std::string& log_path);

// The whole file ("" if it cannot be read).
std::string read_file(const std::string& path);

// Polls the file `log` (a child's output) until it contains every one of `needles`; false on
// timeout.
bool log_shows(const std::string& log, const std::vector<std::string>& needles,
               std::chrono::milliseconds timeout);

// Reads an integer field `"key": N` from a flat JSON text (bcnav-sim --stats); -1 if absent.
long long json_int(const std::string& json, const std::string& key);

}  // namespace bcnav::test
