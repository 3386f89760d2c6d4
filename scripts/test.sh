#!/usr/bin/env bash
# Runs every check and test: formatting, clippy, cargo tests, the Python build
# in a fresh-or-existing .venv, ruff, pytest (slow tests included), and the
# install test (scripts/test-install.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
# Property tests draw from a fixed seed so that a run is reproducible; override
# PROPTEST_RNG_SEED (or set SMOOTHIK_RANDOM_SEEDS=1 for hypothesis) to explore.
export PROPTEST_RNG_SEED=${PROPTEST_RNG_SEED:-20261213}
echo "== cargo fmt --check"
cargo fmt --all -- --check
echo "== cargo clippy -D warnings"
cargo clippy --workspace --all-targets -- -D warnings
echo "== cargo doc (warnings denied)"
RUSTDOCFLAGS="-D warnings" cargo doc -p smoothik --no-deps --quiet
echo "== cargo test"
cargo test -p smoothik
echo "== Python build (and the test extra of pyproject.toml)"
bash scripts/setup-venv.sh test
. .venv/bin/activate
echo "== ruff"
ruff check python tests benchmarks
ruff format --check python tests benchmarks
echo "== pytest"
python -m pytest -q
echo "== install test (wheel into a clean venv)"
bash scripts/test-install.sh
