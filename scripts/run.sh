#!/usr/bin/env bash
# Sets up a virtual environment (.venv) and flies the main job: the forest mission, companion
# against the bundled PX4-like simulator (started as a subprocess, lockstep), with the paper's
# quadrotor. Outputs (summary JSON, per-tick CSV, plots) go to out/. Extra args go to `offboard fly`.
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then "$PY" -m venv .venv; fi
.venv/bin/python -m pip install -q --upgrade pip >/dev/null
.venv/bin/python -m pip install -q -e .
mkdir -p out
exec .venv/bin/offboard fly --scenario configs/scenarios/forest.yaml \
  --summary out/forest_summary.json --log out/forest_log.csv --plot out "$@"
