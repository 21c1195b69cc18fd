// tests/support's start_program, what the integration, alloc and timing tests start bcnav's
// programs with: a program of BCNAV_BIN_DIR (here a script the test writes), run in the test's
// folder as a tools::Child; wait() gives the exit code, -signal, or nothing while it runs;
// destroyed while it runs, it is killed and reaped.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/support/programs.hpp"

namespace bcnav::test {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

class StartProgram : public ::testing::Test {
 protected:
  // A fake bcnav program in a bin folder of the test's own: prints its arguments and working
  // folder, then exits with $1 or, given "sleep", sleeps.
  void SetUp() override {
    const fs::path bin = temp_path("bin");
    fs::create_directories(bin);
    {
      std::ofstream script(bin / "bcnav-fake");
      script << "#!/bin/sh\necho \"args: $*\"\necho \"in: $(pwd -P)\"\n"
                "if [ \"$1\" = sleep ]; then exec sleep 60; fi\nexit \"$1\"\n";
    }
    fs::permissions(bin / "bcnav-fake", fs::perms::owner_all);
    ASSERT_EQ(setenv("BCNAV_BIN_DIR", bin.c_str(), 1), 0);
  }
};

TEST_F(StartProgram, WaitReturnsTheExitCodeAndTheLogHasTheOutput) {
  const std::string log = temp_path("fake.log");
  tools::Child p = start_program("bcnav-fake", {"4", "two words"}, log);
  EXPECT_EQ(p.wait(20s), 4);
  EXPECT_EQ(read_file(log), "args: 4 two words\nin: " + fs::canonical(temp_dir()).string() + "\n");
}

TEST_F(StartProgram, WaitReturnsNothingWhileItRunsAndMinusTheSignalAfter) {
  tools::Child p = start_program("bcnav-fake", {"sleep"}, temp_path("sleep.log"));
  EXPECT_FALSE(p.wait(200ms).has_value());
  p.signal(SIGKILL);
  EXPECT_EQ(p.wait(20s), -SIGKILL);
}

TEST_F(StartProgram, IsKilledAndReapedWhenDestroyed) {
  pid_t pid = -1;
  {
    tools::Child p = start_program("bcnav-fake", {"sleep"}, temp_path("destroyed.log"));
    ASSERT_TRUE(log_shows(temp_path("destroyed.log"), {"in: "}, 20s));
    pid = p.pid();
  }
  const int rc = kill(pid, 0);
  const int err = errno;
  EXPECT_EQ(rc, -1);
  EXPECT_EQ(err, ESRCH);
}

TEST_F(StartProgram, AProgramThatIsNotBuiltIsAClearError) {
  try {
    tools::Child p = start_program("bcnav-not-built", {}, temp_path("not_built.log"));
    FAIL() << "started";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bcnav-not-built"), std::string::npos) << e.what();
  }
}

TEST(TestFiles, JsonIntReadsAFlatField) {
  EXPECT_EQ(json_int("{\"accepted\": 300, \"lost\": 0}", "accepted"), 300);
  EXPECT_EQ(json_int("{\"accepted\": 300, \"lost\": 0}", "lost"), 0);
  EXPECT_EQ(json_int("{\"accepted\": 300}", "stale"), -1);
}

}  // namespace
}  // namespace bcnav::test
