#!/usr/bin/env bash
# Set up .venv and run the main job: a closed-loop simulated course, scored, with a plot.
# Extra arguments go to `hrbr-nav run` (e.g. --course course1_figure8 --law pure_pursuit).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/bootstrap.sh
export PATH="$PWD/.venv/bin:$PATH"
export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
mkdir -p out
hrbr-nav run --course course2_c --law hrbr_fuzzy --plot out/course2_c_hrbr_fuzzy.png "$@"
echo "plot: out/course2_c_hrbr_fuzzy.png"
