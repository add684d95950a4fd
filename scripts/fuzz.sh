#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/) with clang, ASan and UBSan in ${SPH_FUZZ_BUILD:-build-fuzz}
# and runs each for a bounded time on a copy of its seed corpus (fuzz/corpus/<target>/).
# Usage: scripts/fuzz.sh [SECONDS_PER_TARGET (default 60)] [TARGET ...]   (targets: scene vdb points;
# points only when named: it has an open finding, docs/robustness.md)
# Exits non-zero on any crash, hang (-timeout), leak, out-of-memory or sanitizer report; the
# input that caused it is kept in the work folder (printed) as crash-*, timeout-*, leak-* or
# oom-*. Reproduce one with: build-fuzz/fuzz/fuzz_<target> FILE
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-60}
shift $(( $# > 0 ? 1 : 0 ))
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(scene vdb)
case $seconds in
    ''|*[!0-9]*) echo "fuzz.sh: seconds must be a whole number, got '$seconds'" >&2; exit 2 ;;
esac
build=${SPH_FUZZ_BUILD:-$root/build-fuzz}
export CCACHE_DIR=${CCACHE_DIR:-$HOME/.cache/ccache}
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$root}
# These builds carry debug info (line tables), for which ccache by default hashes the build
# folder: a clone in another folder missed every object (the warm CI run of ccce282). Not
# hashing it only leaves the debug info's compilation folder that of the first clone.
export CCACHE_NOHASHDIR=${CCACHE_NOHASHDIR:-true}
"$root/scripts/install-deps.sh" --fuzz # clang and libFuzzer, if missing

CC=clang CXX=clang++ cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DSPH_BUILD_FUZZ=ON >/dev/null
cmake --build "$build" -j "${SPH_JOBS:-2}" --target "${targets[@]/#/fuzz_}"
echo "fuzz.sh: built after ${SECONDS} s"

work=$(mktemp -d "${TMPDIR:-/tmp}/sph_fuzz.XXXXXX")
# Leak checks on; allocations that fail return null (std::bad_alloc for new) instead of aborting,
# so that a library refusing a huge size is not a finding; anything over 2 GB still is.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$root/fuzz/lsan.supp:print_suppressions=0}
# The targets run side by side, one process each (libFuzzer fuzzes on one thread): on 2 cores
# the two default targets take the wall time of one (docs/robustness.md, "The fuzz targets
# side by side").
# run_target T: fuzzes fuzz_T on its corpus copy; its exit status goes to $work/T.status.
run_target() {
    local t=$1 rc=0 dict=()
    [ -f "$root/fuzz/$t.dict" ] && dict=(-dict="$root/fuzz/$t.dict")
    # TMPDIR: fuzz_vdb's input file, one per process.
    TMPDIR="$work/$t-tmp" "$build/fuzz/fuzz_$t" "${dict[@]}" -max_total_time="$seconds" \
        -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
        -artifact_prefix="$work/$t-artifacts/" "$work/$t" >"$work/$t.log" 2>&1 || rc=$?
    echo "$rc" >"$work/$t.status"
}
for t in "${targets[@]}"; do
    corpus="$work/$t"
    mkdir -p "$corpus" "$work/$t-artifacts" "$work/$t-tmp"
    cp "$root/fuzz/corpus/$t/"* "$corpus/"
    echo "fuzz.sh: fuzz_$t for ${seconds} s ($(ls "$corpus" | wc -l) seeds)"
    run_target "$t" &
done
wait
status=0
for t in "${targets[@]}"; do
    if [ "$(cat "$work/$t.status" 2>/dev/null)" = 0 ]; then
        grep -E '^stat::(number_of_executed_units|average_exec_per_sec|peak_rss_mb)' \
            "$work/$t.log" | sed "s/^/fuzz.sh: fuzz_$t: /"
        echo "fuzz.sh: fuzz_$t: corpus grew to $(ls "$work/$t" | wc -l) inputs"
    else
        status=1
        echo "fuzz.sh: fuzz_$t FAILED (exit status $(cat "$work/$t.status" 2>/dev/null || echo unknown)); log $work/$t.log, inputs:" >&2
        ls "$work/$t-artifacts/" >&2
        grep -E 'ERROR|SUMMARY|runtime error|fuzz_' "$work/$t.log" | head -20 >&2
    fi
done
if [ $status -eq 0 ]; then
    rm -rf "$work"
fi
exit $status
