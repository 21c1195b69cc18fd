#!/usr/bin/env bash
# The README's first command: installs what is missing, builds, and runs the main job.
# For now the main job is the simulation on its default world, driven over DDS in lockstep by
# a scripted driver: both print what goes over the wire, and the job writes a camera image
# and a top-down map of the world as PNG into out/main/.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
BCNAV_TARGETS="bcnav-sim bcnav-drive-script bcnav-world" tools/build.sh

world="${1:-train_open_square}"
duration="${BCNAV_DURATION:-20}"
domain="${BCNAV_DOMAIN:-$(( $$ % 200 + 10 ))}"
out="out/main"
mkdir -p "$out"
bin=build/bin

"$bin/bcnav-world" map "$world" -o "$out/map_$world.png"
"$bin/bcnav-world" view "$world" --spawn 0 -o "$out/camera_${world}_spawn0.png"

"$bin/bcnav-sim" --world "$world" --clock lockstep --domain "$domain" --duration "$duration" &
sim_pid=$!
trap 'kill $sim_pid 2>/dev/null || true' EXIT INT TERM
"$bin/bcnav-drive-script" --domain "$domain" --duration "$duration" \
  --camera-png "$out/camera_${world}_over_dds.png"
wait $sim_pid
trap - EXIT INT TERM

echo
echo "main job done. Pictures:"
ls -1 "$out"/*.png | sed 's/^/  /'
