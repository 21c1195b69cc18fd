// Starting, signalling and reaping a child process in tests (bcnav-sim and friends).
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace bcnav::test {

// Where the project's binaries are: CTest sets BCNAV_BIN_DIR.
inline std::string bin_dir() {
  const char* d = std::getenv("BCNAV_BIN_DIR");
  if (d == nullptr) throw std::runtime_error("BCNAV_BIN_DIR is not set (run the test via ctest)");
  return d;
}

// A DDS domain no other test on this machine is using: each call claims one with an exclusive
// lock file under the temporary folder, held until the process exits. (A domain derived from
// the pid alone collided now and then between tests that ctest runs side by side.) `offset`
// only spreads the starting point of the search.
inline int test_domain(int offset = 0) {
  const unsigned start = static_cast<unsigned>(getpid()) * 7u + static_cast<unsigned>(offset);
  for (unsigned i = 0; i < 100; ++i) {
    const int domain = 100 + static_cast<int>((start + i) % 100u);
    const auto lock = std::filesystem::temp_directory_path() /
                      ("bcnav-test-domain-" + std::to_string(domain) + ".lock");
    const int fd = open(lock.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    if (flock(fd, LOCK_EX | LOCK_NB) == 0) return domain;  // fd stays open: the lock is held
    close(fd);
  }
  throw std::runtime_error("no free DDS domain in 100..199 for this test");
}

inline std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A file name in a folder of this test process's own under the system's temporary folder.
// Polls the file `log` (a child's output) until it contains every one of `needles`; false on
// timeout.
inline bool log_shows(const std::string& log, const std::vector<std::string>& needles,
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

inline std::string temp_path(const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("bcnav_test_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

// Reads an integer field `"key": N` from a flat JSON text (bcnav-sim --stats); -1 if absent.
inline long long json_int(const std::string& json, const std::string& key) {
  const std::regex re("\"" + key + "\": ([0-9]+)");
  std::smatch m;
  if (!std::regex_search(json, m, re)) return -1;
  return std::stoll(m[1].str());
}

class ChildProcess {
 public:
  // Starts `program` (a name in bin_dir()) with `args`; stdout and stderr go to `log_path`.
  ChildProcess(const std::string& program, const std::vector<std::string>& args,
               const std::string& log_path) {
    std::vector<std::string> argv_s{bin_dir() + "/" + program};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    const int rc = posix_spawn(&pid_, argv[0], &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) throw std::runtime_error("cannot start " + argv_s[0]);
  }
  ~ChildProcess() {
    if (pid_ > 0 && !status_) {
      kill(pid_, SIGKILL);
      int st = 0;
      waitpid(pid_, &st, 0);
    }
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  void signal(int sig) { kill(pid_, sig); }

  // Exit code, or -signal if killed by one; nullopt when still running after `timeout`.
  std::optional<int> wait(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!status_) {
      int st = 0;
      const pid_t r = waitpid(pid_, &st, WNOHANG);
      if (r == pid_) {
        status_ = WIFEXITED(st) ? WEXITSTATUS(st) : -WTERMSIG(st);
        break;
      }
      if (std::chrono::steady_clock::now() > deadline) return std::nullopt;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return status_;
  }

 private:
  pid_t pid_ = -1;
  std::optional<int> status_;
};

}  // namespace bcnav::test
