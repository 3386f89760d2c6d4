#!/usr/bin/env bash
# The main job: builds smoothik into .venv (with its runtime dependencies
# only; scripts/test.sh adds the test tools) and runs the thesis benchmark,
# writing report/ (report.md, results.json, results.csv, PNGs). Extra
# arguments go to `smoothik bench` (e.g. --quick, --out DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-venv.sh
. .venv/bin/activate
smoothik bench --out report "$@"
