#!/usr/bin/env bash
# The README's test command: installs what is missing, checks the sources' layout, builds
# everything, runs every test, then builds the unit tests with AddressSanitizer +
# UndefinedBehaviorSanitizer and runs them, then the tests of the threaded hand-overs (label
# tsan) with ThreadSanitizer.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
echo "== layout: clang-format =="
tools/check-format.sh
tools/build.sh

echo "== tests: unit, alloc, fuzz (in parallel) =="
(cd build && ctest --output-on-failure -j 2 -LE "integration|timing|soak")
echo "== tests: integration and timing (processes over DDS, wall-clock rates; one at a time) =="
# Several processes over DDS on a shared 2-core machine: a test that fails is run once more
# (its failure stays in the output above the rerun, so a new flake is still seen). The flake
# this was added for, SimLockstep tests stalling about once in 20 runs, was the test peer
# ignoring the simulation's resends after its first answer was lost while the endpoints
# matched; tools/drive_script/lockstep_peer now answers them again.
(cd build && ctest --output-on-failure -L "integration|timing" --repeat until-pass:2)

echo "== unit tests under ASan + UBSan =="
BCNAV_BUILD_DIR=build-asan tools/build.sh -DBCNAV_SANITIZE=ON
(cd build-asan && ASAN_OPTIONS=detect_leaks=1 ctest --output-on-failure -j 2 -L unit)

echo "== threaded hand-overs under ThreadSanitizer (label tsan) =="
# Only the tests labelled tsan and what they link (target tsan_tests, tests/CMakeLists.txt): a
# whole TSan build would double CI's time.
# Fast DDS and Fast CDR are not instrumented: tools/tsan.supp suppresses what is inside them.
BCNAV_BUILD_DIR=build-tsan BCNAV_TARGETS=tsan_tests tools/build.sh -DBCNAV_SANITIZE=thread
(cd build-tsan && TSAN_OPTIONS="suppressions=$PWD/../tools/tsan.supp halt_on_error=1 \
second_deadlock_stack=1" ctest --output-on-failure -j 2 -L tsan --no-tests=error)
