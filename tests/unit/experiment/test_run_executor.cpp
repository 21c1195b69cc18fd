// One run's supervision (tools/experiment/run_executor.hpp) with stand-in programs: shell
// scripts named like bcnav-record, bcnav-controller and bcnav-sim. A run whose processes never
// connected is started once more and its first attempt's logs are kept; one that fails the
// same way every time fails, naming both attempts; a failure of a process is not retried.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/support/temp_files.hpp"
#include "tools/common/domain_claim.hpp"
#include "tools/experiment/run_executor.hpp"

namespace bcnav::tools::experiment {
namespace {

namespace fs = std::filesystem;

class RunExecutor : public ::testing::Test {
 protected:
  void SetUp() override {
    // In the test process's folder, kept when a test fails (tests/support/temp_files.hpp).
    root_ = test::temp_path(std::string("run_executor_") +
                            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(root_ / "bin");
    fs::create_directories(root_ / "out");
    // The controller and the simulation end cleanly after a moment, like a short run.
    script("bcnav-controller", "trap 'exit 0' INT TERM\nsleep 1\nexit 0\n");
    script("bcnav-sim", "sleep 0.3\nexit 0\n");
    options_.bin_dir = (root_ / "bin").string();
    options_.out_dir = (root_ / "out").string();
    options_.recorder_ready_within = std::chrono::seconds(1);
    options_.stop_grace = std::chrono::seconds(2);
    run_.entry.id = "b8/seed1/train/c1-w";
    run_.entry.dir = "b8/seed1/train/c1-w";
    run_.entry.world_path = "w";
    run_.record_args = {"-o", "run.mcap"};
  }

  void script(const std::string& name, const std::string& body) {
    const fs::path p = root_ / "bin" / name;
    std::ofstream(p) << "#!/bin/sh\n" << body;
    fs::permissions(p, fs::perms::owner_all);
  }
  // A recorder that matches the controller's writers from the `ready_from`-th start on (1:
  // always), counting its starts in a file.
  void recorder(int ready_from) {
    const std::string count = (root_ / "recorder_starts").string();
    script("bcnav-record", "n=$(cat " + count + " 2>/dev/null || echo 0); n=$((n+1)); echo $n > " +
                               count + "\nif [ $n -ge " + std::to_string(ready_from) +
                               " ]; then\n  echo 'recording bcnav/drive'\n"
                               "  echo 'recording bcnav/activations'\n"
                               "  echo 'recording bcnav/status'\nfi\n"
                               "trap 'exit 0' INT TERM\nwhile :; do sleep 0.05; done\n");
  }
  RunResult execute() {
    Monitor monitor(claim_domain(kTestDomains));
    return execute_run(run_, options_, monitor, nullptr);
  }
  fs::path run_dir() const { return root_ / "out" / run_.entry.dir; }

  fs::path root_;
  ExecutorOptions options_;
  PlannedRun run_;
};

TEST_F(RunExecutor, ARunThatConnectsIsDoneAtOnce) {
  recorder(1);
  const RunResult r = execute();
  EXPECT_EQ(r.outcome, RunOutcome::kDone) << r.error;
  EXPECT_TRUE(r.startup_failures.empty());
  EXPECT_FALSE(fs::exists(run_dir() / "attempt-1"));
}

TEST_F(RunExecutor, ARunWhoseProcessesNeverConnectedIsStartedOnceMore) {
  recorder(2);
  const RunResult r = execute();
  EXPECT_EQ(r.outcome, RunOutcome::kDone) << r.error;
  ASSERT_EQ(r.startup_failures.size(), 1u);
  EXPECT_NE(r.startup_failures[0].find("was not recording the controller's topics"),
            std::string::npos)
      << r.startup_failures[0];
  // The first attempt's logs are kept apart; the second attempt wrote its own.
  EXPECT_TRUE(fs::exists(run_dir() / "attempt-1" / "bcnav-record.log"));
  EXPECT_TRUE(fs::exists(run_dir() / "attempt-1" / "bcnav-controller.log"));
  EXPECT_TRUE(fs::exists(run_dir() / "bcnav-record.log"));
  EXPECT_TRUE(fs::exists(run_dir() / "bcnav-sim.log"));
  EXPECT_TRUE(fs::exists(run_dir() / "commands.txt"));
}

TEST_F(RunExecutor, NeverConnectingTwiceFailsNamingBothAttempts) {
  recorder(3);
  const RunResult r = execute();
  EXPECT_EQ(r.outcome, RunOutcome::kFailed);
  EXPECT_TRUE(r.never_connected);
  ASSERT_EQ(r.startup_failures.size(), 1u);
  EXPECT_NE(r.error.find("bcnav-record"), std::string::npos) << r.error;
}

TEST_F(RunExecutor, AProcessThatFailsIsNotStartedAgain) {
  recorder(1);
  script("bcnav-sim", "echo 'bcnav-sim: bad world' >&2\nexit 2\n");
  const RunResult r = execute();
  EXPECT_EQ(r.outcome, RunOutcome::kFailed);
  EXPECT_FALSE(r.never_connected);
  EXPECT_TRUE(r.startup_failures.empty());
  EXPECT_NE(r.error.find("bcnav-sim"), std::string::npos) << r.error;
  EXPECT_FALSE(fs::exists(run_dir() / "attempt-1"));
}

}  // namespace
}  // namespace bcnav::tools::experiment
