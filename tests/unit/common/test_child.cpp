// tools/common's Child, as bcnav-experiment and the tests run their programs: exit code and
// signal, the log, stop (SIGINT, then SIGKILL), own process group and working folder, killed
// when destroyed, and SIGTERM when its parent dies. The programs are /bin/sh scripts.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/programs.hpp"
#include "tests/support/temp_files.hpp"
#include "tests/unit/common/fork_helper.hpp"
#include "tools/common/child.hpp"

namespace bcnav::tools {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

// A shell running `script`, in the test's folder, its output in `<log>.log` there.
std::unique_ptr<Child> shell(const std::string& script, const std::string& log) {
  return std::make_unique<Child>("sh", "/bin/sh", std::vector<std::string>{"-c", script},
                                 test::temp_dir(), test::temp_path(log + ".log"));
}

// True once no process `pid` runs any more (gone, or a zombie waiting for init).
bool gone(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string fields[3];
  if (!(stat >> fields[0] >> fields[1] >> fields[2])) return true;
  return fields[2] == "Z";
}

TEST(Child, ReturnsTheExitCodeAndLogsStdoutAndStderr) {
  auto c = shell("echo to stdout; echo to stderr >&2; exit 3", "exit3");
  ASSERT_TRUE(c->wait_for(20s));
  EXPECT_TRUE(c->exited());
  EXPECT_EQ(c->status(), 3);
  EXPECT_EQ(c->describe_status(), "exit code 3");
  EXPECT_EQ(test::read_file(c->log_path()), "to stdout\nto stderr\n");
  EXPECT_EQ(c->log_tail(1), "    | to stderr\n");
  EXPECT_EQ(c->log_tail(), "    | to stdout\n    | to stderr\n");
}

TEST(Child, ASignalEndsItWithMinusTheSignal) {
  auto c = shell("exec sleep 60", "signalled");
  EXPECT_FALSE(c->wait_for(200ms));
  EXPECT_FALSE(c->exited());
  c->signal(SIGTERM);
  ASSERT_TRUE(c->wait_for(20s));
  EXPECT_EQ(c->status(), -SIGTERM);
  EXPECT_EQ(c->describe_status().rfind("killed by signal 15 (", 0), 0u) << c->describe_status();
}

TEST(Child, StopIsSigintThenSigkillAfterTheGrace) {
  auto polite = shell("exec sleep 60", "polite");
  EXPECT_TRUE(polite->stop(20s));
  EXPECT_EQ(polite->status(), -SIGINT);

  // Ignores SIGINT (the disposition survives exec): killed once the grace is over.
  auto stubborn = shell("trap '' INT; echo ready; exec sleep 60", "stubborn");
  ASSERT_TRUE(test::log_shows(stubborn->log_path(), {"ready"}, 20s));
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(stubborn->stop(300ms));
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 300ms);
  EXPECT_EQ(stubborn->status(), -SIGKILL);
  EXPECT_EQ(stubborn->describe_status().rfind("killed by signal 9 (", 0), 0u);
}

TEST(Child, RunsInItsOwnProcessGroupAndFolder) {
  const fs::path cwd = test::temp_path("cwd");
  fs::create_directories(cwd);
  auto c = std::make_unique<Child>("sh", "/bin/sh",
                                   std::vector<std::string>{"-c", "pwd -P; exec sleep 60"},
                                   cwd.string(), test::temp_path("cwd.log"));
  ASSERT_TRUE(test::log_shows(c->log_path(), {"\n"}, 20s));
  EXPECT_EQ(test::read_file(c->log_path()), fs::canonical(cwd).string() + "\n");
  // Its own group: a Ctrl-C on the terminal does not reach it, the parent stops it.
  EXPECT_EQ(getpgid(c->pid()), c->pid());
  EXPECT_NE(getpgid(c->pid()), getpgrp());
}

TEST(Child, IsKilledAndReapedWhenDestroyed) {
  auto c = shell("exec sleep 60", "destroyed");
  const pid_t pid = c->pid();
  ASSERT_GT(pid, 0);
  EXPECT_FALSE(c->poll());
  c.reset();
  // Reaped: no such process, not even a zombie, and no child left to wait for.
  const int rc = kill(pid, 0);
  const int err = errno;
  EXPECT_EQ(rc, -1);
  EXPECT_EQ(err, ESRCH);
  EXPECT_EQ(waitpid(pid, nullptr, WNOHANG), -1);
}

TEST(Child, GetsSigtermWhenItsParentDies) {
  // A helper process starts the child, reports its pid and dies without cleaning up, as a
  // SIGKILLed experiment would.
  test::temp_dir();  // made here, not in the helper
  const test::Helper helper = test::fork_helper(
      [] { return shell("exec sleep 60", "orphan").release()->pid(); }, test::AfterReport::kExit);
  const pid_t child = helper.value;
  ASSERT_EQ(waitpid(helper.pid, nullptr, 0), helper.pid);
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (!gone(child) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(20ms);
  EXPECT_TRUE(gone(child)) << "pid " << child << " outlived its parent";
  if (!gone(child)) kill(child, SIGKILL);
}

TEST(Child, AProgramThatCannotBeExecutedExits127) {
  Child c("missing", test::temp_path("no-such-program"), {}, test::temp_dir(),
          test::temp_path("missing.log"));
  ASSERT_TRUE(c.wait_for(20s));
  EXPECT_EQ(c.status(), 127);
}

TEST(Child, AnUnwritableLogIsAnError) {
  EXPECT_THROW(Child("sh", "/bin/sh", {"-c", "true"}, test::temp_dir(),
                     test::temp_path("no-such-folder/x.log")),
               std::runtime_error);
}

}  // namespace
}  // namespace bcnav::tools
