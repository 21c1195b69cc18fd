// One child process (bcnav-sim, bcnav-controller, bcnav-record, ...), for bcnav-experiment and
// for the tests: started with fork + exec in a process group of its own, so a Ctrl-C on the
// terminal reaches the parent only and the parent decides how each child stops; with SIGTERM as
// its parent-death signal, so not even a SIGKILLed parent leaves children behind; stdout and
// stderr go to a log file.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace bcnav::tools {

class Child {
 public:
  // `program`: a path; `cwd`: the child's working folder; `log`: stdout+stderr (truncated).
  // Throws std::runtime_error when it cannot be started. Start it from a thread that outlives
  // it: the parent-death signal follows the thread that forked, not the process.
  Child(std::string name, const std::string& program, const std::vector<std::string>& args,
        const std::string& cwd, const std::string& log);
  // A child still running is killed (SIGKILL) and reaped: never an orphan.
  ~Child();
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  const std::string& name() const { return name_; }
  pid_t pid() const { return pid_; }
  const std::string& log_path() const { return log_; }

  // Reaps without blocking; true once it has exited.
  bool poll();
  bool exited() const { return status_.has_value(); }
  // Exit code, or -signal when a signal ended it. Only after exited().
  int status() const { return *status_; }
  // "exit code 1" / "killed by signal 9 (Killed)".
  std::string describe_status() const;
  // Waits up to `timeout`; true when it has exited.
  bool wait_for(std::chrono::milliseconds timeout);
  // Waits up to `timeout`: status() once it has exited, nullopt while it still runs.
  std::optional<int> wait(std::chrono::milliseconds timeout);
  // Does nothing once it has been reaped (its pid may belong to another process by then).
  void signal(int sig) const;
  // SIGINT, then SIGKILL after `grace`; always reaps. True if it exited within the grace.
  bool stop(std::chrono::milliseconds grace);

  // The last `lines` lines of the log.
  std::string log_tail(int lines = 15) const;

 private:
  std::string name_;
  std::string log_;
  pid_t pid_ = -1;
  std::optional<int> status_;
};

// The last `lines` lines of a text file, each indented with "    | " ("" if it cannot be read).
std::string file_tail(const std::string& path, int lines);

}  // namespace bcnav::tools
