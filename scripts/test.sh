#!/usr/bin/env bash
# Set up .venv and run every check: ruff, mypy and the whole pytest suite (ROS processes too).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/bootstrap.sh test
export PATH="$PWD/.venv/bin:$PATH"
# ROS 2 discovery stays on this machine; each ROS test picks its own ROS_DOMAIN_ID.
export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
export PYTHONUNBUFFERED=1
export MPLBACKEND=Agg

echo '== ruff check'; ruff check .
echo '== ruff format --check'; ruff format --check .
echo '== mypy'; mypy hrbr_fuzzy_nav sim_jackal test bench
echo '== pytest'
set +e
pytest --cov --cov-report=term:skip-covered -p no:cacheprovider "$@"
code=$?
set -e
if [ "$code" -eq 5 ]; then
  echo 'error: pytest collected no tests' >&2
fi
exit "$code"
