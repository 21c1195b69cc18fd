#!/usr/bin/env bash
# Installs every Debian package that bcnav's build, tests and tools need. Idempotent, and
# silent when everything is already there. Run as root or with sudo available.
set -euo pipefail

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
