#!/usr/bin/env bash
# Create (or refresh) .venv with the package and everything it needs, from the package index.
# Usage: scripts/bootstrap.sh [extra ...]   e.g. scripts/bootstrap.sh test
set -euo pipefail
cd "$(dirname "$0")/.."

pick_python() {
  local candidates=("${PYTHON:-}" python3 python3.13 python3.12 python3.11 python3.10 python)
  for py in "${candidates[@]}"; do
    [ -n "$py" ] || continue
    command -v "$py" >/dev/null 2>&1 || continue
    if "$py" -c 'import sys; sys.exit(0 if (3, 10) <= sys.version_info[:2] <= (3, 13) else 1)' \
        >/dev/null 2>&1; then
      echo "$py"
      return 0
    fi
  done
  echo "error: need Python 3.10-3.13 (set PYTHON=/path/to/python)" >&2
  return 1
}

extras="ros"
for extra in "$@"; do extras="$extras,$extra"; done
stamp=".venv/.hrbr-installed-$extras"
if [ ! -x .venv/bin/python ]; then
  py=$(pick_python)
  echo "creating .venv with $py ($("$py" --version 2>&1))" >&2
  "$py" -m venv .venv
fi
if [ ! -f "$stamp" ] || [ setup.py -nt "$stamp" ]; then
  .venv/bin/python -m pip install --quiet --disable-pip-version-check --upgrade pip
  .venv/bin/python -m pip install --quiet --disable-pip-version-check -e ".[$extras]"
  touch "$stamp"
fi
