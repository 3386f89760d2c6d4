#!/usr/bin/env bash
# Creates .venv (if missing) and builds smoothik into it in release mode
# (maturin develop), which installs the package's runtime dependencies from
# pyproject.toml. Arguments name extras of pyproject.toml to install as well
# (scripts/test.sh passes `test`): every list of packages lives in
# pyproject.toml, none here. Idempotent; safe on a fresh clone.
#   bash scripts/setup-venv.sh          # the main job's needs only
#   bash scripts/setup-venv.sh test     # and the test tool chain
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
    "$PY" -m venv .venv
fi
. .venv/bin/activate
# The build tool, as pyproject.toml's [build-system] requires it.
mapfile -t build_requires < <(python - <<'PYEOF'
try:
    import tomllib
except ModuleNotFoundError:  # Python < 3.11: the TOML reader pip carries
    from pip._vendor import tomli as tomllib
with open("pyproject.toml", "rb") as f:
    print("\n".join(tomllib.load(f)["build-system"]["requires"]))
PYEOF
)
python -m pip install --quiet "${build_requires[@]}"
extras=$(IFS=,; echo "$*")
# A wheel over a newer source release (a test tool without a wheel for this
# Python would otherwise be compiled from source).
export PIP_PREFER_BINARY=1
maturin develop --release --quiet ${extras:+--extras "$extras"}
# With the test extra: the packages pyproject lists under [tool.smoothik] test-no-deps,
# installed without their dependencies (see there why).
case ",$extras," in
*,test,*)
    mapfile -t no_deps < <(python - <<'PYEOF'
try:
    import tomllib
except ModuleNotFoundError:  # Python < 3.11: the TOML reader pip carries
    from pip._vendor import tomli as tomllib
with open("pyproject.toml", "rb") as f:
    print("\n".join(tomllib.load(f)["tool"]["smoothik"]["test-no-deps"]))
PYEOF
    )
    python -m pip install --quiet --no-deps "${no_deps[@]}"
    ;;
esac
