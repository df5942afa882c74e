#!/usr/bin/env bash
# Fuzzes every reader of user input (issue 16 item 8; docs/reliability.md,
# "Fuzzing"): the case parser and validator, the vehicle file, the grid file
# with its expansion, the measured-profile CSV and the `--set KEY=VALUE`
# parser. The property of each target is in tests/support/input_properties.rs:
# no panic (errors are fine, and are input errors), and what is accepted is
# accepted again identically.
#
#   scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]
#
# Runs the targets one after the other (default all, 60 s each) at the lowest
# CPU priority, then minimises each corpus (a libFuzzer merge, as `cargo fuzz
# cmin`). Needs the
# nightly toolchain and cargo-fuzz (`cargo install cargo-fuzz`). Not run in CI:
# CI runs the property tests (`input_properties` in the verification suite).
#
# Kept in the repository: fuzz/corpus/<target>/ (the minimised corpus, the
# starting point of the next run) and fuzz/artifacts/<target>/ (inputs that
# panicked: each is a bug, fixed with a regression test). Seeds: the shipped
# cases, vehicles and grids, and fuzz/seeds/<target>/. A log of each run is
# written to fuzz/logs/ (not kept).
#
# One process at a time (a shared machine). Environment: FUZZ_TIMEOUT_S (one
# input, default 30), FUZZ_RSS_MB (memory of the process, default 2048).
set -euo pipefail

root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
seconds="${1:-60}"
shift || true
all=(case vehicle grid measured_csv set_override)
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=("${all[@]}")
timeout_s="${FUZZ_TIMEOUT_S:-30}"
rss_mb="${FUZZ_RSS_MB:-2048}"

if ! cargo +nightly fuzz --version >/dev/null 2>&1; then
    echo "scripts/fuzz.sh: needs the nightly toolchain and cargo-fuzz:" >&2
    echo "  rustup toolchain install nightly && cargo install cargo-fuzz" >&2
    exit 2
fi

# The seeds of each target besides its own corpus (read, never written).
seeds() {
    case "$1" in
        case) echo "$root/cases $root/cases/benchmarks" ;;
        vehicle) echo "$root/cases/vehicles" ;;
        grid) echo "$root/cases/studies" ;;
        measured_csv) echo "$root/fuzz/seeds/measured_csv" ;;
        set_override) echo "$root/fuzz/seeds/set_override" ;;
        *) echo "scripts/fuzz.sh: unknown target $1 (one of: ${all[*]})" >&2; exit 2 ;;
    esac
}

# One build directory for the whole project: the nightly, instrumented build
# lives beside the stable one (FUZZ_TARGET_DIR overrides it). Release with
# debug assertions and overflow checks (-a): an overflow is a bug too. No
# sanitizer: the project has no unsafe code, and libFuzzer catches panics
# without one (faster). Built once; the targets then run as plain binaries.
target_dir="${FUZZ_TARGET_DIR:-$root/target/fuzz}"
bin="$target_dir/x86_64-unknown-linux-gnu/release"
nice -n 19 cargo +nightly fuzz build --fuzz-dir "$root/fuzz" --target-dir "$target_dir" -O -a -s none

mkdir -p fuzz/logs
stamp="$(date -u +%Y%m%dT%H%M%SZ)"
summary="fuzz/logs/$stamp-summary.txt"
echo "fuzz run $stamp (commit $(git rev-parse --short HEAD 2>/dev/null || echo unknown)), ${seconds} s per target" | tee "$summary"

status=0
for t in "${targets[@]}"; do
    read -r -a extra <<<"$(seeds "$t")"
    corpus="$root/fuzz/corpus/$t"
    artifacts="$root/fuzz/artifacts/$t"
    mkdir -p "$corpus" "$artifacts"
    log="fuzz/logs/$stamp-$t.log"
    echo "== $t: ${seconds} s, log $log"
    set +e
    nice -n 19 "$bin/$t" "$corpus" "${extra[@]}" \
        -max_total_time="$seconds" -timeout="$timeout_s" -rss_limit_mb="$rss_mb" \
        -max_len=16384 -dict="$root/fuzz/dict/toml.dict" -print_final_stats=1 \
        -artifact_prefix="$artifacts/" >"$log" 2>&1
    rc=$?
    set -e
    execs="$( (grep -h 'stat::number_of_executed_units' "$log" || true) | awk '{s += $2} END {print s + 0}')"
    crashes="$(find "$artifacts" -type f | wc -l)"
    echo "$t: exit $rc, $execs executions in $seconds s, $crashes artefact(s) in fuzz/artifacts/$t" | tee -a "$summary"
    [ "$rc" -eq 0 ] || status=1
    # Keep the corpus small: the inputs that cover what the whole does
    # (what `cargo fuzz cmin` does: a libFuzzer merge into an empty dir),
    # cut to 2 KiB (the shipped files, longer, are read as seeds each run).
    fresh="$(mktemp -d)"
    if nice -n 19 "$bin/$t" -merge=1 "$fresh" "$corpus" -timeout="$timeout_s" \
        -rss_limit_mb="$rss_mb" -max_len=2048 >>"$log" 2>&1; then
        rm -rf "$corpus" && mv "$fresh" "$corpus"
    else
        rm -rf "$fresh"
        status=1
    fi
    echo "   corpus: $(find "$corpus" -type f | wc -l) files, $(cat "$corpus"/* 2>/dev/null | wc -c) bytes" | tee -a "$summary"
done
echo "summary in $summary"
exit "$status"
