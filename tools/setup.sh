#!/usr/bin/env bash
# Installs every Debian package that bcnav's build, tests and tools need. Idempotent, and
# silent when everything is already there. Run as root or with sudo available. Also installs
# the JavaScript check of the MCAP recordings (tests/js: npm ci) when its lock file changed.
#
#   --peers   also the benchmark peers of `bcnav-bench nn` (CMake option BCNAV_PEERS): libtorch,
#             OpenBLAS and jemalloc (docs/benchmarks.md). Not needed to build, test or run bcnav.
#             OpenBLAS becomes the system's libblas.so.3/liblapack.so.3 alternative.
set -euo pipefail

peers=0
for arg in "$@"; do
  case "$arg" in
    --peers) peers=1 ;;
    -h|--help) sed -n '2,7p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "setup: unknown argument: $arg (known: --peers)" >&2; exit 2 ;;
  esac
done

packages=(
  # toolchain
  build-essential cmake ninja-build pkg-config git
  # libraries
  libeigen3-dev libsimbody-dev libopencv-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  # DDS: Fast DDS 2.9, Fast CDR, the IDL compiler and the fastdds CLI
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  # DDS-Security: tools/make-secure-dir.sh makes the CA, the identities and signs the documents
  openssl
  # MCAP recordings (bcnav_mcap): zstd and lz4 chunks, zlib's CRC32
  liblz4-dev libzstd-dev zlib1g-dev
  # tests and benchmarks; clang + its runtime build the libFuzzer target (tests/fuzz);
  # clang-format checks the layout of every source file (tools/check-format.sh)
  libgtest-dev libgmock-dev libbenchmark-dev clang libclang-rt-14-dev clang-format
  # the two-hosts test (tests/integration/test_two_hosts.cpp): ip netns, veth
  iproute2
)
# Node for the JavaScript MCAP check (tests/js). Only from apt when there is no node at all:
# Debian's npm over another Node installation (e.g. NodeSource's) conflicts with it.
if ! command -v node >/dev/null; then
  packages+=(nodejs npm)
fi
if [ "$peers" -eq 1 ]; then
  packages+=(
    # benchmark peers (BCNAV_PEERS=ON): the CNN in libtorch and OpenCV dnn; OpenBLAS and
    # jemalloc for the tuned libtorch run (docs/benchmarks.md)
    libopencv-dnn-dev libtorch-dev libopenblas0-pthread libjemalloc2
  )
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -gt 0 ]; then
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "setup: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
    sudo="sudo"
  fi
  echo "setup: installing ${missing[*]}"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >/dev/null
  echo "setup: done"
fi

# The JavaScript check's packages, exactly as locked (as the invoking user, not root).
js_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/tests/js"
if [ -f "$js_dir/package-lock.json" ] &&
   { [ ! -d "$js_dir/node_modules" ] || [ "$js_dir/package-lock.json" -nt "$js_dir/node_modules" ]; }; then
  if ! command -v npm >/dev/null; then
    echo "setup: npm not found: the JavaScript MCAP check (tests/js) stays skipped" >&2
  else
    echo "setup: npm ci in tests/js"
    (cd "$js_dir" && npm ci --no-audit --no-fund --loglevel=error)
    touch "$js_dir/node_modules"  # newer than the lock file now, so the next run skips this
  fi
fi
