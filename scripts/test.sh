#!/usr/bin/env bash
# The project's whole test suite, as CI runs it:
#   1. the gates: formatting (cargo fmt --check), lints (clippy, warnings are
#      errors; missing_docs is a workspace lint), the API docs (rustdoc,
#      warnings are errors: broken links fail),
#   2. builds the wheel into a fresh virtualenv (pip install ., maturin backend)
#      and checks the extension's type stubs against it (mypy stubtest),
#   3. runs the Rust tests (cargo test --workspace), which leave MCAP samples
#      in $MONORAIL_MCAP_SAMPLES, and builds the benches (cargo bench --no-run),
#   4. reads every MCAP sample with Foxglove's reader (@mcap/core, Node),
#   5. runs pytest against the installed wheel (including the Python `mcap`
#      reader on the same samples).
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT="$(pwd)"
# Each step says when it starts (seconds since the suite began): the CI
# budget is 25 minutes on 2 cores, and the log shows where it goes.
step() { echo "==> $1   [${SECONDS}s]"; }
VENV="$ROOT/.venv-test"

# The MCAP checker needs Node.js and npm: say so before anything is built.
for tool in node npm; do
    if ! command -v "$tool" >/dev/null 2>&1; then
        echo "error: '$tool' not found: the MCAP check (tests/node) needs Node.js >= 18 and npm" >&2
        exit 1
    fi
done

# Cheap gates first: a formatting slip fails in seconds, not after the build.
step "cargo fmt --all --check"
cargo fmt --all --check
step "cargo clippy --workspace --all-targets -- -D warnings"
cargo clippy --workspace --all-targets -- -D warnings
step "cargo doc --workspace --no-deps (RUSTDOCFLAGS=-D warnings)"
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps

# Where the Rust tests leave MCAP files for the two independent readers;
# old samples (and temporaries of killed runs) are removed first so that only
# this run's files are checked.
export MONORAIL_MCAP_SAMPLES="${MONORAIL_MCAP_SAMPLES:-$ROOT/target/mcap-samples}"
mkdir -p "$MONORAIL_MCAP_SAMPLES"
find "$MONORAIL_MCAP_SAMPLES" -maxdepth 1 -type f \( -name '*.mcap' -o -name '.*.mcap.*.tmp' \) -delete

# The CLI binary `cargo test` builds, which pytest compares the wheel with.
export MONORAIL_VBI_BIN="${MONORAIL_VBI_BIN:-$ROOT/target/debug/monorail-vbi}"

PYTHON="${PYTHON:-python3}"
step "fresh virtualenv in $VENV"
rm -rf "$VENV"
"$PYTHON" -m venv "$VENV"
# shellcheck disable=SC1091
source "$VENV/bin/activate"
python -m pip install --quiet --upgrade pip

step "building and installing the wheel (pip install .[test])"
python -m pip install --quiet ".[test]"

# The stubs (python/monorail_vbi/_monorail_vbi.pyi) against the compiled
# module as installed: every name, signature and default. Run outside the
# source tree so that the installed package is the one imported; mypy's
# cache goes to the throwaway virtualenv.
step "mypy stubtest monorail_vbi._monorail_vbi (against the installed wheel)"
(cd "$VENV" && python -m mypy.stubtest monorail_vbi._monorail_vbi)

step "cargo test --workspace"
cargo test --workspace

# The benches build; running them is scripts/bench*.sh's job, not CI's.
# Built with the dev profile, whose artifacts `cargo test` has just made:
# the bench profile would compile the whole dependency tree a third time
# (6 minutes of a 2-core CI machine) to check code that the dev build
# checks as well.
step "cargo bench --workspace --no-run --profile dev"
cargo bench --workspace --no-run --profile dev

step "MCAP samples read by Foxglove's reader (@mcap/core, tests/node)"
(cd "$ROOT/tests/node" && npm ci --no-audit --no-fund --loglevel=error)
node "$ROOT/tests/node/check_mcap.mjs" "$MONORAIL_MCAP_SAMPLES"

# Two worker processes (pytest-xdist) on the 2-core CI machine: the docs'
# Python blocks are one long test, the other files run beside it. Every test
# writes only to its own tmp_path, so the split changes no result.
step "pytest (against the installed wheel, -n auto)"
cd "$ROOT/tests/python"
python -m pytest -q -n auto
echo "==> all passed   [${SECONDS}s]"
