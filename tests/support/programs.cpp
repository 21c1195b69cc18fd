#include "tests/support/programs.hpp"

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "tools/common/domain_claim.hpp"

namespace bcnav::test {

std::string bin_dir() {
  const char* d = std::getenv("BCNAV_BIN_DIR");
  if (d == nullptr) throw std::runtime_error("BCNAV_BIN_DIR is not set (run the test via ctest)");
  return d;
}

int test_domain(int offset) {
  constexpr tools::DomainRange range = tools::kTestDomains;
  const unsigned count = static_cast<unsigned>(range.last - range.first + 1);
  const unsigned spread = static_cast<unsigned>(getpid()) * 7u + static_cast<unsigned>(offset);
  return tools::claim_domain(range, range.first + static_cast<int>(spread % count));
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool log_shows(const std::string& log, const std::vector<std::string>& needles,
               std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const std::string text = read_file(log);
    bool all = true;
    for (const auto& n : needles) all = all && text.find(n) != std::string::npos;
    if (all) return true;
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

long long json_int(const std::string& json, const std::string& key) {
  const std::regex re("\"" + key + "\": ([0-9]+)");
  std::smatch m;
  if (!std::regex_search(json, m, re)) return -1;
  return std::stoll(m[1].str());
}

namespace {

// The program's path; a clear error for one that is not built (exec would only exit 127).
std::string program_path(const std::string& program) {
  const std::string path = bin_dir() + "/" + program;
  if (access(path.c_str(), X_OK) != 0) {
    throw std::runtime_error("cannot start " + program + ": " + path + " is not an executable");
  }
  return path;
}

}  // namespace

tools::Child start_program(const std::string& program, const std::vector<std::string>& args,
                           const std::string& log_path) {
  return tools::Child(program, program_path(program), args, temp_dir(), log_path);
}

}  // namespace bcnav::test
