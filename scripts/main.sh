#!/usr/bin/env bash
# The main job: builds smoothik into .venv and runs it. Until the thesis
# benchmark lands this is the demo (FK and Jacobian of every built-in robot).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-venv.sh
. .venv/bin/activate
smoothik demo "$@"
