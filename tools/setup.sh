#!/usr/bin/env bash
# Installs every Debian package that bcnav's build, tests and tools need. Idempotent, and
# silent when everything is already there. Run as root or with sudo available.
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
  libeigen3-dev libsimbody-dev libopencv-dev libyaml-cpp-dev libcli11-dev
  # DDS: Fast DDS 2.9, Fast CDR, the IDL compiler and the fastdds CLI
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
)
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
[ ${#missing[@]} -eq 0 ] && exit 0

sudo=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "setup: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
  sudo="sudo"
fi
echo "setup: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >/dev/null
echo "setup: done"
