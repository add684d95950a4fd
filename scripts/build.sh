#!/usr/bin/env bash
# Configures and builds sphvdb (Release) into ${SPH_BUILD_DIR:-build}: the targets in
# SPH_BUILD_TARGETS, by default `all` and `benchmarks` (bench/, which no test runs; the quick
# start and scripts/test.sh build `all` only).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${SPH_BUILD_DIR:-$root/build}
export CCACHE_DIR=${CCACHE_DIR:-$HOME/.cache/ccache}
# Paths relative to the source folder, so that clones elsewhere share the cache.
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$root}
jobs=${SPH_JOBS:-$(nproc)}
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release ${SPH_CMAKE_ARGS:-} >/dev/null
# shellcheck disable=SC2086 # a list of targets
cmake --build "$build" -j "$jobs" --target ${SPH_BUILD_TARGETS:-all benchmarks}
