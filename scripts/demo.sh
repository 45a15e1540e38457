#!/usr/bin/env bash
# Set up .venv and run the main job: course2_c driven by both laws in closed loop, with the
# Pinocchio Jackal simulator, the controller and the evaluator as three processes over DDS;
# prints each law's score beside the paper's simulated numbers and writes one plot.
# Extra arguments go to `hrbr-nav closed-loop` (e.g. --course course1_figure8 --model kinematic).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/bootstrap.sh
export PATH="$PWD/.venv/bin:$PATH"
export MPLBACKEND=Agg
export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
stamp=$(date -u +%Y%m%dT%H%M%S)
hrbr-nav closed-loop --course course2_c --law hrbr_fuzzy pure_pursuit --model dynamic \
  --out "out/closed_loop_$stamp" --plot out/closed_loop.png "$@"
