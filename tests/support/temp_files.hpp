// This test process's folder for the files its tests and their child processes write:
// "<tmp>/bcnav_test_<pid>/", made on first use. When the test program ends it is removed if
// every test passed, and kept otherwise, its path printed once ("bcnav test files kept in ..."),
// so that what a failed test left behind can be read afterwards.
#pragma once

#include <string>

namespace bcnav::test {

// The folder (an absolute path), created empty the first time it is asked for.
std::string temp_dir();
// A file name in that folder.
std::string temp_path(const std::string& name);

}  // namespace bcnav::test
