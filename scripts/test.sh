#!/usr/bin/env bash
# Sets up a virtual environment (.venv) and runs the test suites. Used by the README and .ci/run.
#   0. ruff (pyflakes, import order, syntax; [tool.ruff] in pyproject.toml) on the whole repository;
#   1. the main suite, in parallel (tests/, except tests/px4 and the realtime-marked tests);
#   1b. the realtime-marked tests (wall-clock windows), serially;
#   2. the real-PX4 suite (tests/px4), serially: each test boots PX4 v1.16 SITL through
#      scripts/px4_sitl.sh (../shared/px4_sitl/run). Without ../shared/px4_sitl it skips, saying why.
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then "$PY" -m venv .venv; fi
.venv/bin/python -m pip install -q --upgrade pip >/dev/null
.venv/bin/python -m pip install -q -e '.[test]'
.venv/bin/ruff check .
.venv/bin/python -m pytest -n 2 -m "not realtime and not soak" --ignore=tests/px4 --durations=25 "$@"
.venv/bin/python -m pytest -p no:xdist -m "realtime and not soak" --ignore=tests/px4 "$@"
exec .venv/bin/python -m pytest -p no:xdist tests/px4 -ra
