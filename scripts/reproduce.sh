#!/usr/bin/env bash
# Reruns every seed study (cases/studies/*.toml and the smooth reference in
# cases/studies/smooth/) and regenerates the report (docs/report/ by default:
# python -m monorail_vbi.report, docs/sweeps.md "Figures and the report").
#
# usage: scripts/reproduce.sh [--quick] [--seeds N] [--points K] [--jobs J]
#                             [--fidelity | --fidelity-only] [--fidelity-seeds N]
#                             [--fidelity-points K] [--runs DIR]
#                             [--report DIR] [--update] [GRID_NAME ...]
#   --quick     smoke run: 2 seeds per point and at most 3 values per other
#               axis (90 cases; docs/validation.md "Seed studies" has
#               the times measured)
#   --seeds N   irregularity seeds per point (default: as the grid, 20)
#   --points K  at most K values of every other axis (first, middle, last)
#   --jobs J    sweep worker threads (default 1; results do not depend on it)
#   --fidelity  also each grid's fidelity map (issue 14 item 4): a reduced copy
#               with solver.fidelity = multibody, decoupled, force, into
#               RUNS/<grid>-fidelity (the grids on a rigid track and those
#               with a fidelity axis of their own are left out). Off by
#               default: it triples a grid's cost, so it runs reduced:
#   --fidelity-only  the fidelity maps only (the grids themselves not run)
#   --fidelity-seeds N   seeds per point of the fidelity maps (default 1)
#   --fidelity-points K  values per other axis of the maps (default 3)
#   --runs DIR  where the sweeps go (default target/studies; kept, and a
#               rerun resumes the cases already done with the same input)
#   --report DIR  the report's directory (default docs/report)
#   --update    keep the sections of the report already in --report whose
#               studies have no sweep in --runs (regenerate some studies only)
#   GRID_NAME   only these grids (file names without .toml, e.g. seed001-speed)
# The report is built from every sweep in --runs (each subdirectory with a
# manifest.json), not only those run now: run a subset of grids into a runs
# directory that holds the others' sweeps and the report still has them all.
# A reduced run (--quick, --seeds, --points) writes reduced copies of the grids
# (scripts/reduce_grid.py); their titles say so (the report shows them), and
# so does a note at the top of the report page.
# MONORAIL_VBI_BIN selects the binary (default: target/release/monorail-vbi,
# built here); PYTHON the interpreter with monorail_vbi and matplotlib
# installed (pip install ".[report]"). The sweeps run under nice -n 5.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT="$(pwd)"
SEEDS="" POINTS="" JOBS=1 RUNS="$ROOT/target/studies" REPORT="$ROOT/docs/report" ONLY=()
FIDELITY="" MAIN=yes FSEEDS=1 FPOINTS=3 UPDATE=()
while [ $# -gt 0 ]; do
    case "$1" in
        --quick) SEEDS=2 POINTS=3 ;;
        --seeds) SEEDS="$2"; shift ;;
        --points) POINTS="$2"; shift ;;
        --jobs) JOBS="$2"; shift ;;
        --fidelity) FIDELITY=yes ;;
        --fidelity-only) FIDELITY=yes MAIN="" ;;
        --fidelity-seeds) FSEEDS="$2"; shift ;;
        --fidelity-points) FPOINTS="$2"; shift ;;
        --update) UPDATE=(--update) ;;
        --runs) RUNS="$2"; shift ;;
        --report) REPORT="$2"; shift ;;
        -h|--help) sed -n '2,38p' "$0"; exit 0 ;;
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
# sweep GRID NAME: runs GRID into RUNS/NAME (resuming what is done)
sweep() {
    local out="$RUNS/$2" resume=() t0
    [ -f "$out/manifest.json" ] && resume=(--resume)
    t0=$(date +%s)
    nice -n 5 "$MONORAIL_VBI_BIN" sweep "$1" --out "$out" --jobs "$JOBS" -q "${resume[@]}" >/dev/null
    echo "$2: $(( $(date +%s) - t0 )) s"
}
for g in "${grids[@]}"; do
    name=$(basename "$g" .toml)
    grid="$g"
    if [ -n "$reduced" ]; then
        grid="$RUNS/grids/$name.toml"
        "$PYTHON" scripts/reduce_grid.py "$g" "$grid" ${SEEDS:+--seeds "$SEEDS"} ${POINTS:+--points "$POINTS"}
    fi
    [ -n "$MAIN" ] && sweep "$grid" "$name"
    # a fidelity map needs a bridge (on a rigid track every fidelity is the car alone) and is not
    # made of a grid that has a fidelity axis already, nor of one whose map is a shipped grid
    # (seed001-speed: seed001-speed-fidelity.toml; the map would overwrite that grid's sweep)
    if [ -n "$FIDELITY" ] && ! grep -q '^solver.fidelity' "$g" \
        && [ ! -f "$(dirname "$g")/$name-fidelity.toml" ] \
        && ! grep -q '^\[rigid_track\]' "$(dirname "$g")/$(sed -n 's/^base_case *= *"\(.*\)"/\1/p' "$g")"; then
        "$PYTHON" scripts/reduce_grid.py "$g" "$RUNS/grids/$name-fidelity.toml" --fidelity \
            --seeds "$FSEEDS" --points "$FPOINTS"
        sweep "$RUNS/grids/$name-fidelity.toml" "$name-fidelity"
    fi
done
echo "sweeps: $(( $(date +%s) - start )) s"
# every sweep in RUNS, not only those run now
dirs=()
for m in "$RUNS"/*/manifest.json; do
    [ -f "$m" ] && dirs+=("$(dirname "$m")")
done
note=()
if [ -n "$reduced" ]; then
    note=(--note "Reduced run: ${SEEDS:-all} irregularity seeds per point${POINTS:+, at most $POINTS values per other axis} (scripts/reproduce.sh ${SEEDS:+--seeds $SEEDS }${POINTS:+--points $POINTS}); the grids ask for 20 seeds and every point.")
fi
"$PYTHON" -m monorail_vbi.report "${dirs[@]}" --out "$REPORT" --papers cases/studies "${note[@]}" "${UPDATE[@]}"
echo "report: $REPORT/index.html ($(( $(date +%s) - start )) s in all)"
