#!/usr/bin/env bash
# The install test (issue 12, item 3): builds a wheel (maturin build --release,
# reusing target/), installs it into a clean virtual environment with no test
# tools, and runs what a new user runs first: smoothik --help, smoothik demo,
# smoothik bench --quick (into a temporary folder) and import smoothik.
# Needs maturin in .venv (scripts/setup-venv.sh installs it).
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PYTHON:-python3}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/smoothik-install.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
echo "-- wheel"
.venv/bin/maturin build --release --quiet --out "$tmp/wheels"
echo "-- clean venv"
"$PY" -m venv "$tmp/venv"
py="$tmp/venv/bin/python"
"$py" -m pip install --quiet "$tmp"/wheels/smoothik-*.whl
"$py" - <<'PYEOF'
import importlib.util
import sys

found = [m for m in ("pytest", "hypothesis", "mypy", "ruff") if importlib.util.find_spec(m)]
sys.exit(f"the clean venv has test tools: {found}" if found else 0)
PYEOF
cd "$tmp"  # not the repository: the installed package only
echo "-- smoothik --help"
"$tmp/venv/bin/smoothik" --help > /dev/null
echo "-- smoothik demo"
"$tmp/venv/bin/smoothik" demo > /dev/null
echo "-- smoothik bench --quick"
"$tmp/venv/bin/smoothik" bench --quick --no-progress --out "$tmp/report"
test -s "$tmp/report/report.md"
echo "-- import smoothik"
"$py" -c "import smoothik; assert smoothik.robots.names()"
echo "install test passed"
