#!/usr/bin/env bash
# Quick start, command two: installs what is missing, builds, runs the whole test suite.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
t=$SECONDS
"$root/scripts/install-deps.sh" --tests
echo "test.sh: dependencies: $((SECONDS - t)) s"
t=$SECONDS
SPH_BUILD_TARGETS=${SPH_BUILD_TARGETS:-all} "$root/scripts/build.sh"
echo "test.sh: build: $((SECONDS - t)) s"
cd "${SPH_BUILD_DIR:-$root/build}"
t=$SECONDS
status=0
ctest --output-on-failure -j "$(nproc)" --timeout 900 "$@" || status=$?
echo "test.sh: ctest: $((SECONDS - t)) s"
exit $status
