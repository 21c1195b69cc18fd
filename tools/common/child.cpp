#include "tools/common/child.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <deque>
#include <fstream>
#include <stdexcept>
#include <thread>

namespace bcnav::tools {

Child::Child(std::string name, const std::string& program, const std::vector<std::string>& args,
             const std::string& cwd, const std::string& log)
    : name_(std::move(name)), log_(log) {
  std::vector<std::string> argv_s{program};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);

  // Everything the child needs is prepared before fork(): between fork() and exec() a child of
  // a multi-threaded process may only make async-signal-safe calls.
  const int log_fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log_fd < 0) {
    throw std::runtime_error("cannot write " + log + ": " + std::strerror(errno));
  }
  const pid_t parent = getpid();
  pid_ = fork();
  if (pid_ < 0) {
    const int err = errno;
    close(log_fd);
    pid_ = -1;
    throw std::runtime_error("cannot start " + program + ": " + std::strerror(err));
  }
  if (pid_ == 0) {
    // Own process group: the terminal's SIGINT goes to the foreground group, which the child
    // is then not in - the parent stops its children itself. SIGTERM when the parent
    // dies, even by SIGKILL, so that no child outlives it (a recorder still closes its file).
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);  // the parent died before prctl took effect
    // Default dispositions and an empty mask, whatever the parent has.
    for (int sig : {SIGINT, SIGTERM, SIGPIPE}) ::signal(sig, SIG_DFL);
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    const int null_fd = open("/dev/null", O_RDONLY);
    if (null_fd < 0 || dup2(null_fd, 0) < 0 || dup2(log_fd, 1) < 0 || dup2(log_fd, 2) < 0 ||
        chdir(cwd.c_str()) != 0) {
      _exit(127);
    }
    execv(argv[0], argv.data());
    _exit(127);  // exec failed: the log is empty and the exit code says so
  }
  close(log_fd);
}

Child::~Child() {
  if (pid_ > 0 && !status_) {
    kill(pid_, SIGKILL);
    int st = 0;
    waitpid(pid_, &st, 0);
  }
}

bool Child::poll() {
  if (status_) return true;
  int st = 0;
  const pid_t r = waitpid(pid_, &st, WNOHANG);
  if (r == pid_) status_ = WIFEXITED(st) ? WEXITSTATUS(st) : -WTERMSIG(st);
  return status_.has_value();
}

std::string Child::describe_status() const {
  if (!status_) return "still running";
  if (*status_ >= 0) return "exit code " + std::to_string(*status_);
  return "killed by signal " + std::to_string(-*status_) + " (" + strsignal(-*status_) + ")";
}

bool Child::wait_for(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!poll()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

std::optional<int> Child::wait(std::chrono::milliseconds timeout) {
  if (!wait_for(timeout)) return std::nullopt;
  return *status_;
}

void Child::signal(int sig) const {
  if (pid_ > 0 && !status_) kill(pid_, sig);
}

bool Child::stop(std::chrono::milliseconds grace) {
  if (poll()) return true;
  signal(SIGINT);
  if (wait_for(grace)) return true;
  signal(SIGKILL);
  int st = 0;
  waitpid(pid_, &st, 0);
  status_ = WIFEXITED(st) ? WEXITSTATUS(st) : -WTERMSIG(st);
  return false;
}

std::string Child::log_tail(int lines) const {
  return file_tail(log_, lines);
}

std::string file_tail(const std::string& path, int lines) {
  std::ifstream in(path);
  std::deque<std::string> last;
  std::string line;
  while (std::getline(in, line)) {
    last.push_back(line);
    if (static_cast<int>(last.size()) > lines) last.pop_front();
  }
  std::string out;
  for (const auto& l : last) out += "    | " + l + "\n";
  return out;
}

}  // namespace bcnav::tools
