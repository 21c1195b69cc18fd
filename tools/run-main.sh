#!/usr/bin/env bash
# The README's first command: installs what is missing, builds, and runs the main job: the
# simulated robot (bcnav-sim) and the controller (bcnav-controller) as two processes over DDS
# in lockstep, on the default world. The controller drives with the laser (the paper's first
# training cycles) while its CNN learns online to predict the boundary cells from the camera.
# It writes a map and a camera view of the world, the controller's event log, summaries and
# the trained weights into out/main/.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
BCNAV_TARGETS="bcnav-sim bcnav-controller bcnav-world" tools/build.sh

world="${1:-train_open_square}"
duration="${BCNAV_DURATION:-60}"
cells="${BCNAV_CELLS:-b8}"
domain="${BCNAV_DOMAIN:-$(( $$ % 200 + 10 ))}"
out="out/main"
mkdir -p "$out"
bin=build/bin

"$bin/bcnav-world" map "$world" -o "$out/map_$world.png"
"$bin/bcnav-world" view "$world" --spawn 0 -o "$out/camera_${world}_spawn0.png"

echo "== bcnav-sim and bcnav-controller, lockstep, domain $domain, $duration simulated seconds =="
"$bin/bcnav-sim" --world "$world" --clock lockstep --domain "$domain" --duration "$duration" \
  --print-every 10 --stats "$out/sim_stats.json" &
sim_pid=$!
trap 'kill $sim_pid 2>/dev/null || true' EXIT INT TERM
"$bin/bcnav-controller" --clock lockstep --domain "$domain" --duration "$duration" \
  --mode train-laser --cells "$cells" --print-every 10 --score-untrained \
  --log "$out/events.csv" --stats "$out/controller_stats.json" \
  --save-weights "$out/weights_${cells}.bcnw"
wait $sim_pid
trap - EXIT INT TERM

echo
echo "main job done. Outputs in $out/:"
ls -1 "$out" | sed 's/^/  /'
