// A forked copy of the test process for the tests that need a parent that dies: it runs
// `report` (no gtest assertions in there), sends the int it returns back through a pipe and
// then exits at once without any clean-up, or waits to be killed.
#pragma once

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <stdexcept>

namespace bcnav::test {

enum class AfterReport { kExit, kWaitForKill };

struct Helper {
  pid_t pid;
  int value;  // what `report` returned
};

template <class Report>
Helper fork_helper(Report report, AfterReport after) {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    close(fds[0]);
    int value = 0;
    try {
      value = report();
    } catch (...) {
      _exit(1);  // never back into gtest in the copy
    }
    if (write(fds[1], &value, sizeof value) != sizeof value) _exit(1);
    while (after == AfterReport::kWaitForKill) pause();
    _exit(0);
  }
  close(fds[1]);
  int value = 0;
  const bool reported = read(fds[0], &value, sizeof value) == sizeof value;
  close(fds[0]);
  if (!reported) {
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
    throw std::runtime_error("the helper process reported nothing");
  }
  return {pid, value};
}

}  // namespace bcnav::test
