#!/usr/bin/env bash
# Installs the controller peers (pink, mink, mujoco and a QP solver) into benchmarks/peers/.venv,
# as setup.sh does for the IK peers (a package that fails to install is reported and skipped).
# smoothik itself: SKIP_SMOOTHIK=1 bash setup.sh first, or run control_teleop.py with
# PYTHONPATH=python from a checkout whose extension is built (maturin develop).
set -uo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
VENV="$HERE/.venv"
PY="${PYTHON:-python3}"
[ -x "$VENV/bin/python" ] || "$PY" -m venv "$VENV" || { echo "control_setup.sh: no venv" >&2; exit 1; }
PIP=("$VENV/bin/python" -m pip --disable-pip-version-check)
failed=()
while read -r line; do
    line="${line%%#*}"
    [ -z "${line// }" ] && continue
    echo "== pip install $line"
    "${PIP[@]}" install -q "$line" || failed+=("$line")
done < "$HERE/control_requirements.txt"
"${PIP[@]}" freeze --all > "$HERE/control-installed-versions.txt"
[ "${#failed[@]}" -gt 0 ] && echo "control_setup.sh: not installed: ${failed[*]}" >&2
exit 0
