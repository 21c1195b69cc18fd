#!/usr/bin/env bash
# The README's first command: installs what is missing, builds, and runs the main job - the
# paper's experiment with the default (short) protocol on the built-in worlds
# (docs/experiment.md): bcnav-sim, bcnav-controller and bcnav-record as separate processes over
# DDS in lockstep, the CNN trained in the five training worlds (two laser-driven cycles, one
# CNN-driven under the safety layer), then tested camera-only in the three test worlds beside
# the laser and blind baselines. Ends with the results table and the path of the HTML report.
#
#   tools/run-main.sh [bcnav-experiment options]   e.g. --cells b8,b12  or  --protocol paper
#
# Output: out/experiment/ (or --out DIR): experiment.json, results.json, results.md,
# report/index.html, and one folder per run with its recording, logs and weights.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
BCNAV_TARGETS="bcnav-sim bcnav-controller bcnav-record bcnav-experiment bcnav-report" tools/build.sh

for arg in "$@"; do
  # With --out the folder is the caller's; the default one is started afresh each time, since
  # the results cover every run in it.
  [ "$arg" = "--out" ] && exec build/bin/bcnav-experiment "$@"
done
rm -rf out/experiment
exec build/bin/bcnav-experiment --out out/experiment "$@"
