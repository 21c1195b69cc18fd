#include "tests/support/temp_files.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <system_error>
#include <utility>

namespace bcnav::test {

namespace {

namespace fs = std::filesystem;

// At the end of the test program (after every suite's tear-down, so no test still writes
// there): the folder goes when every test passed and stays, named, when one failed.
class FolderAtExit : public ::testing::EmptyTestEventListener {
 public:
  explicit FolderAtExit(fs::path dir) : dir_(std::move(dir)) {}
  void OnTestProgramEnd(const ::testing::UnitTest& unit) override {
    if (!unit.Passed()) {
      std::printf("bcnav test files kept in %s\n", dir_.c_str());
      std::fflush(stdout);
      return;
    }
    std::error_code ec;
    fs::remove_all(dir_, ec);
    if (ec) {
      std::printf("bcnav test files: cannot remove %s: %s\n", dir_.c_str(), ec.message().c_str());
      std::fflush(stdout);
    }
  }

 private:
  fs::path dir_;
};

const fs::path& folder() {
  // Made, and the listener registered, on first use: a test binary that never asks for the
  // folder leaves nothing behind and needs nothing set up. Whatever main() the binary has
  // (gtest_main or its own), the listener runs when RUN_ALL_TESTS ends.
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("bcnav_test_" + std::to_string(::getpid()));
    // A folder of this name is a dead process's (pids are reused): start from an empty one.
    fs::remove_all(d);
    fs::create_directories(d);
    ::testing::UnitTest::GetInstance()->listeners().Append(new FolderAtExit(d));
    return d;
  }();
  return dir;
}

}  // namespace

std::string temp_dir() {
  return folder().string();
}

std::string temp_path(const std::string& name) {
  return (folder() / name).string();
}

}  // namespace bcnav::test
