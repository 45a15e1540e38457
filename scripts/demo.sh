#!/usr/bin/env bash
# Set up .venv and run the main job: course2_c driven in closed loop by both laws, scored
# against the paper's numbers, with a plot per law. Extra arguments go to `hrbr-nav run`
# (e.g. --course course1_figure8 --model dynamic).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/bootstrap.sh
export PATH="$PWD/.venv/bin:$PATH"
export MPLBACKEND=Agg
mkdir -p out
for law in hrbr_fuzzy pure_pursuit; do
  hrbr-nav run --course course2_c --law "$law" --plot "out/course2_c_$law.png" "$@"
done
echo 'paper (simulation, Table 10): pure_pursuit 0.0510 / 0.2289 / 53.2771, hrbr_fuzzy 0.0306 / 0.1541 / 52.9149 (RMSE m / max m / CCT s)'
