#!/usr/bin/env bash
# Regenerate docs/tuning.md (issue 11): tune both laws on the same budget, run the sensitivity
# analyses, assemble the page. About 10 minutes on 2 loaded cores (the dynamic rows of the
# reports are most of it). Presets: config/kinematic_real.yaml and config/jackal_real.yaml
# when they exist (issue 10), else the provisional kinematic preset of test/data and the
# default dynamic model; override with KINEMATIC=... DYNAMIC=...
set -euo pipefail
cd "$(dirname "$0")/.."
NAV=${NAV:-.venv/bin/hrbr-nav}
PY=${PY:-.venv/bin/python}
if [[ -z "${KINEMATIC:-}" ]]; then
  if [[ -f config/kinematic_real.yaml ]]; then KINEMATIC=config/kinematic_real.yaml
  else KINEMATIC=test/data/tuning/kinematic_provisional.yaml; fi
fi
if [[ -z "${DYNAMIC:-}" ]]; then
  if [[ -f config/jackal_real.yaml ]]; then DYNAMIC=config/jackal_real.yaml
  else DYNAMIC=config/jackal.yaml; fi
fi
# The shipped tuning courses plus two seeded random smooth courses (seeds disjoint from the
# report's random hold-outs 1-3): trained on the shipped courses alone, the tuned controller
# overfits their waypoint spacing and is worse on random courses (docs/tuning.md).
TRAIN=${TRAIN:-"line_offset_1m step_3m course1_figure8 random:101 random:102"}
SENS_COURSES=${SENS_COURSES:-"step_3m course1_figure8 random:101"}
BUDGET=${BUDGET:-2000}
SEED=${SEED:-0}
OUT=docs/tuning
mkdir -p "$OUT"
# shellcheck disable=SC2086
"$NAV" tune --courses $TRAIN --law hrbr_fuzzy --budget "$BUDGET" --seed "$SEED" \
  --vehicle-config "$KINEMATIC" --dynamic-config "$DYNAMIC" \
  -o config/fuzzy/hrbr_tuned.fis --force --report "$OUT/hrbr_fuzzy"
# shellcheck disable=SC2086
"$NAV" tune --courses $TRAIN --law pure_pursuit --budget "$BUDGET" --seed "$SEED" --popsize 8 \
  --vehicle-config "$KINEMATIC" --dynamic-config "$DYNAMIC" \
  -o config/pure_pursuit_tuned.yaml --force --report "$OUT/pure_pursuit"
# shellcheck disable=SC2086
"$NAV" sensitivity --law hrbr_fuzzy --courses $SENS_COURSES --samples "${SAMPLES:-32}" \
  --vehicle-config "$KINEMATIC" --seed "$SEED" -o "$OUT/sensitivity_hrbr_fuzzy" --force
# shellcheck disable=SC2086
"$NAV" sensitivity --law pure_pursuit --courses $SENS_COURSES --samples "${SAMPLES:-32}" \
  --vehicle-config "$KINEMATIC" --seed "$SEED" -o "$OUT/sensitivity_pure_pursuit" --force
"$PY" -m hrbr_fuzzy_nav.reports.tuning "$OUT" -o docs/tuning.md
