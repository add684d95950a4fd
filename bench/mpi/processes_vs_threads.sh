#!/usr/bin/env bash
# The issue-16 speed check: the same dam break run by 1 process x 2 threads and by
# 2 processes x 1 thread (mpirun), alternating, the load printed before each run; prints the
# wall time of each and the ratio of each 2 x 1 run to the 1 x 2 run before it.
#   bench/mpi/processes_vs_threads.sh BUILD_DIR [PAIRS=2] [FRAMES=6] [SPACING=0.0046] [SPH_SIM OPTIONS...]
# e.g. bench/mpi/processes_vs_threads.sh build 3 6 0.0046 --no-surface --no-points --no-vel
set -euo pipefail
build=$(cd "${1:?usage: $0 BUILD_DIR [PAIRS] [FRAMES] [SPACING] [OPTIONS...]}" && pwd)
pairs=${2:-2} frames=${3:-6} spacing=${4:-0.0046}
shift $(( $# < 4 ? $# : 4 ))
here=$(cd "$(dirname "$0")" && pwd)
source "$here/../../tests/mpi/mpirun_env.sh"
scene="$here/../../scenes/dam_break.json"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
run() { # run LABEL COMMAND...: prints the load and the wall seconds
    local label=$1 start end
    shift
    rm -rf "$work/out"
    printf '%-24s load %s  ' "$label" "$(cut -d' ' -f1 /proc/loadavg)"
    start=$(date +%s.%N)
    "$@" >/dev/null
    end=$(date +%s.%N)
    awk -v a="$start" -v b="$end" 'BEGIN { printf "%.2f s\n", b - a }' | tee "$work/last"
}
common=("$scene" -o "$work/out" -q --frames "$frames" --set "particles.spacing=$spacing" "$@")
for ((p = 0; p < pairs; ++p)); do
    run "1 process x 2 threads" "$build/tools/sph_sim/sph_sim" "${common[@]}" --threads 2
    one=$(cut -d' ' -f1 "$work/last")
    run "2 processes x 1 thread" mpirun -np 2 "$build/tools/sph_sim/sph_sim" "${common[@]}" --threads 1
    two=$(cut -d' ' -f1 "$work/last")
    awk -v a="$one" -v b="$two" 'BEGIN { printf "ratio %.3f\n", b / a }'
done
