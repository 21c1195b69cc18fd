#!/usr/bin/env bash
# Configures and builds bcnav into build/ (or $BCNAV_BUILD_DIR). Extra arguments go to CMake's
# configure step, e.g. tools/build.sh -DBCNAV_SANITIZE=ON.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir="${BCNAV_BUILD_DIR:-build}"
targets=()
[ -n "${BCNAV_TARGETS:-}" ] && read -r -a targets <<< "$BCNAV_TARGETS"
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "$@" >/dev/null
if [ ${#targets[@]} -gt 0 ]; then
  cmake --build "$build_dir" -j "$(nproc)" --target "${targets[@]}"
else
  cmake --build "$build_dir" -j "$(nproc)"
fi
