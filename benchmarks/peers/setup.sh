#!/usr/bin/env bash
# Creates benchmarks/peers/.venv (gitignored) with the peer IK solvers, the packages that ship the
# URDFs (example-robot-data: Panda and UR5; pybullet's pybullet_data: iiwa) and, unless
# SKIP_SMOOTHIK=1, smoothik itself built from this checkout. Installs only into that venv.
# A package that fails to install is reported and skipped: run.py then lists it as unavailable.
# Environment: PYTHON (default python3), SKIP_SMOOTHIK=1, PEERS_UNPINNED=1 (latest versions),
# PEERS_REQUIREMENTS (default requirements.txt here: the list to install) and PEERS_FREEZE (default
# installed-versions.txt here: where pip freeze goes), which benchmarks/mbm/setup.sh sets.
set -uo pipefail

HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$HERE/../.." && pwd)"
VENV="$HERE/.venv"
PY="${PYTHON:-python3}"
REQUIREMENTS="${PEERS_REQUIREMENTS:-$HERE/requirements.txt}"
FREEZE="${PEERS_FREEZE:-$HERE/installed-versions.txt}"

if [ ! -x "$VENV/bin/python" ]; then
    "$PY" -m venv "$VENV" || { echo "setup.sh: could not create $VENV" >&2; exit 1; }
fi
PIP=("$VENV/bin/python" -m pip --disable-pip-version-check)
"${PIP[@]}" install -q --upgrade pip

failed=()
while read -r line; do
    line="${line%%#*}"
    [ -z "${line// }" ] && continue
    [ "${PEERS_UNPINNED:-0}" = 1 ] && line="${line%%==*}"
    echo "== pip install $line"
    "${PIP[@]}" install -q "$line" || failed+=("$line")
done < "$REQUIREMENTS"

if [ "${SKIP_SMOOTHIK:-0}" != 1 ]; then
    echo "== smoothik from $ROOT (maturin, release)"
    # A wheel built into the venv, not an editable install: nothing is written into the checkout.
    WHEELS="$VENV/wheels"
    rm -rf "$WHEELS"
    if "${PIP[@]}" install -q "maturin>=1.5,<2" &&
        (cd "$ROOT" && "$VENV/bin/maturin" build --release -q -i "$VENV/bin/python" -o "$WHEELS") &&
        "${PIP[@]}" install -q --force-reinstall --no-deps "$WHEELS"/smoothik-*.whl; then
        :
    else
        failed+=("smoothik")
    fi
fi

{
    echo "# pip freeze of benchmarks/peers/.venv, written by setup.sh"
    "${PIP[@]}" freeze --all --exclude smoothik
    "$VENV/bin/python" -c 'from importlib.metadata import version as v; print("smoothik==" + v("smoothik"), "(built from this checkout)")' 2>/dev/null
} > "$FREEZE"
echo "== installed versions written to $FREEZE"
if [ "${#failed[@]}" -gt 0 ]; then
    echo "setup.sh: not installed: ${failed[*]} (run.py reports these as unavailable)" >&2
fi
exit 0
