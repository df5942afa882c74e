#!/usr/bin/env bash
# Reruns every seed study (cases/studies/*.toml and the smooth reference in
# cases/studies/smooth/) and regenerates the report (docs/report/ by default:
# python -m monorail_vbi.report, docs/sweeps.md "Figures and the report").
#
# usage: scripts/reproduce.sh [--quick] [--seeds N] [--points K] [--jobs J]
#                             [--runs DIR] [--report DIR] [GRID_NAME ...]
#   --quick     smoke run: 2 seeds per point and at most 3 values per other
#               axis (90 cases; docs/validation.md "Seed studies" has
#               the times measured)
#   --seeds N   irregularity seeds per point (default: as the grid, 20)
#   --points K  at most K values of every other axis (first, middle, last)
#   --jobs J    sweep worker threads (default 1; results do not depend on it)
#   --runs DIR  where the sweeps go (default target/studies; kept, and a
#               rerun resumes the cases already done with the same input)
#   --report DIR  the report's directory (default docs/report)
#   GRID_NAME   only these grids (file names without .toml, e.g. seed001-speed);
#               the report still draws every study already in RUNS
# A reduced run (--quick, --seeds, --points) writes reduced copies of the grids
# (scripts/reduce_grid.py) and says so at the top of the report page.
# MONORAIL_VBI_BIN selects the binary (default: target/release/monorail-vbi,
# built here); PYTHON the interpreter with monorail_vbi and matplotlib
# installed (pip install ".[report]"). The sweeps run under nice -n 5.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT="$(pwd)"
SEEDS="" POINTS="" JOBS=1 RUNS="$ROOT/target/studies" REPORT="$ROOT/docs/report" ONLY=()
while [ $# -gt 0 ]; do
    case "$1" in
        --quick) SEEDS=2 POINTS=3 ;;
        --seeds) SEEDS="$2"; shift ;;
        --points) POINTS="$2"; shift ;;
        --jobs) JOBS="$2"; shift ;;
        --runs) RUNS="$2"; shift ;;
        --report) REPORT="$2"; shift ;;
        -h|--help) sed -n '2,24p' "$0"; exit 0 ;;
        -*) echo "reproduce.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
        *) ONLY+=("$1") ;;
    esac
    shift
done
PYTHON="${PYTHON:-python3}"
if [ -z "${MONORAIL_VBI_BIN:-}" ]; then
    cargo build --release -q -p monorail-vbi-cli
    MONORAIL_VBI_BIN="$ROOT/target/release/monorail-vbi"
fi
mkdir -p "$RUNS/grids"
grids=(cases/studies/*.toml cases/studies/smooth/*.toml)
if [ ${#ONLY[@]} -gt 0 ]; then
    grids=()
    for n in "${ONLY[@]}"; do
        f=cases/studies/"$n".toml
        [ -f "$f" ] || f=cases/studies/smooth/"$n".toml
        [ -f "$f" ] || { echo "reproduce.sh: no grid $n in cases/studies" >&2; exit 2; }
        grids+=("$f")
    done
fi
reduced=""
[ -n "$SEEDS$POINTS" ] && reduced="yes"
start=$(date +%s)
dirs=()
for g in "${grids[@]}"; do
    name=$(basename "$g" .toml)
    grid="$g"
    if [ -n "$reduced" ]; then
        grid="$RUNS/grids/$name.toml"
        "$PYTHON" scripts/reduce_grid.py "$g" "$grid" ${SEEDS:+--seeds "$SEEDS"} ${POINTS:+--points "$POINTS"}
    fi
    out="$RUNS/$name"
    resume=()
    [ -f "$out/manifest.json" ] && resume=(--resume)
    t0=$(date +%s)
    nice -n 5 "$MONORAIL_VBI_BIN" sweep "$grid" --out "$out" --jobs "$JOBS" -q "${resume[@]}" >/dev/null
    echo "$name: $(( $(date +%s) - t0 )) s"
    dirs+=("$out")
done
echo "sweeps: $(( $(date +%s) - start )) s"
# With GRID_NAMEs the report is still drawn from every study of the shipped
# grids already in RUNS (the ones not rerun keep their last results), not
# from the rerun ones alone, which would drop the others from the page.
if [ ${#ONLY[@]} -gt 0 ]; then
    dirs=()
    for g in cases/studies/*.toml cases/studies/smooth/*.toml; do
        out="$RUNS/$(basename "$g" .toml)"
        [ -f "$out/manifest.json" ] && dirs+=("$out")
    done
    echo "report from the ${#dirs[@]} studies in $RUNS"
fi
note=()
if [ -n "$reduced" ]; then
    note=(--note "Reduced run: ${SEEDS:-all} irregularity seeds per point${POINTS:+, at most $POINTS values per other axis} (scripts/reproduce.sh ${SEEDS:+--seeds $SEEDS }${POINTS:+--points $POINTS}); the grids ask for 20 seeds and every point.")
fi
"$PYTHON" -m monorail_vbi.report "${dirs[@]}" --out "$REPORT" --papers cases/studies "${note[@]}"
echo "report: $REPORT/index.html ($(( $(date +%s) - start )) s in all)"
