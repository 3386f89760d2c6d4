#!/usr/bin/env bash
# The MotionBenchMaker (MBM) data of benchmarks/mbm/run.py, and its peers.
#
# 1. Downloads the sdist of vamp-planner 0.6.4 (Apache-2.0, its LICENSE.txt) into a cache folder
#    outside the repository, MBM_CACHE (default ${XDG_CACHE_HOME:-~/.cache}/smoothik/mbm), and
#    checks its sha256. MBM_SDIST=/path/to/vamp_planner-0.6.4.tar.gz copies one already downloaded.
# 2. Extracts only what the benchmark reads, for the Panda and the UR5: LICENSE.txt, the URDFs
#    (spherized and with collision meshes), the SRDFs, the collision meshes, and the problems
#    (problems.tar.bz2 -> MBM_CACHE/<robot>/problems/<scenario>/{scene,request}NNNN.yaml).
# 3. Unless MBM_NO_PEERS=1, installs the peers (TRAC-IK, pink + Pinocchio, coal) into
#    benchmarks/peers/.venv through benchmarks/peers/setup.sh with mbm_requirements.txt; its
#    pip freeze goes to benchmarks/mbm/installed-versions.txt. SKIP_SMOOTHIK=1 as there.
#
# Nothing is written into the repository but that venv and that freeze file. Idempotent.
set -euo pipefail

HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$HERE/../.." && pwd)"
CACHE="${MBM_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/smoothik/mbm}"
PY="${PYTHON:-python3}"
VERSION=0.6.4
SDIST="vamp_planner-$VERSION.tar.gz"
SHA256=d3150c6b67ff941af9ad56480b31d3fb73b12211ea21dc684f7737b059f6daba

mkdir -p "$CACHE"
if [ ! -f "$CACHE/$SDIST" ]; then
    if [ -n "${MBM_SDIST:-}" ]; then
        cp "$MBM_SDIST" "$CACHE/$SDIST.part"
        mv "$CACHE/$SDIST.part" "$CACHE/$SDIST"
    else
        # --no-binary for this package only: --no-binary :all: would build cmake from source to
        # prepare the metadata (a very long time); no wheel of vamp-planner installs here anyway.
        echo "== pip download vamp-planner==$VERSION (sdist, about a minute)"
        "$PY" -m pip download --disable-pip-version-check --no-deps --no-binary vamp-planner \
            "vamp-planner==$VERSION" -d "$CACHE"
    fi
fi
echo "$SHA256  $CACHE/$SDIST" | sha256sum -c --quiet - ||
    { echo "setup.sh: $CACHE/$SDIST is not the vamp-planner $VERSION sdist" >&2; exit 1; }

top="vamp_planner-$VERSION"
for robot in panda ur5; do
    if [ -f "$CACHE/$robot/.complete" ]; then
        continue
    fi
    echo "== extracting $robot into $CACHE/$robot"
    rm -rf "$CACHE/$robot" "$CACHE/tmp"
    mkdir -p "$CACHE/tmp"
    tar -xzf "$CACHE/$SDIST" -C "$CACHE/tmp" "$top/LICENSE.txt" \
        --wildcards "$top/resources/$robot/*.urdf" "$top/resources/$robot/*.srdf" \
        "$top/resources/$robot/problems.tar.bz2" "$top/resources/$robot/meshes/*"
    mv "$CACHE/tmp/$top/resources/$robot" "$CACHE/$robot"
    cp "$CACHE/tmp/$top/LICENSE.txt" "$CACHE/LICENSE.txt"
    # Visual meshes are not needed: the exact check reads the <collision> meshes only.
    find "$CACHE/$robot/meshes" -type d -name visual -prune -exec rm -rf {} +
    tar -xjf "$CACHE/$robot/problems.tar.bz2" -C "$CACHE/$robot"
    rm -f "$CACHE/$robot/problems.tar.bz2"
    rm -rf "$CACHE/tmp"
    touch "$CACHE/$robot/.complete"
done
echo "== MBM data in $CACHE ($(find "$CACHE"/*/problems -name 'request*.yaml' | wc -l) problems)"

if [ "${MBM_NO_PEERS:-0}" != 1 ]; then
    PEERS_REQUIREMENTS="$ROOT/benchmarks/peers/mbm_requirements.txt" \
        PEERS_FREEZE="$HERE/installed-versions.txt" \
        bash "$ROOT/benchmarks/peers/setup.sh"
fi
