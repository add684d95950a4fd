#!/usr/bin/env bash
# sph_sim under mpirun (docs/parallel.md): a dam break with surface tension, adhesion, a still
# sphere and an oscillating paddle gives the same frames, particles, obstacle meshes and restart
# states on 1 to 4 processes as one process alone, with either pressure solver; a run on 3
# processes continued on 2 (--resume) too; a killed process stops the run, leaves only complete
# files, and --resume finishes it with the same frames; the anisotropic surface kernel, sources,
# sinks and open faces too; and a run that settles first (time.settle).
#   mpi_sim.sh SPH_SIM WORKDIR SCENES
set -euo pipefail
sim=$1 work=$2 scenes=$3
source "$(dirname "$0")/mpirun_env.sh"
rm -rf "$work"
mkdir -p "$work"
cd "$work"
fail() { echo "mpi_sim: FAIL: $*" >&2; exit 1; }
# Two VDB files alike but for the random UUID OpenVDB writes at bytes 21 to 56.
same_vdb() { cmp -s <(head -c 21 "$1"; tail -c +58 "$1") <(head -c 21 "$2"; tail -c +58 "$2"); }
# same_run REFERENCE DIR WHAT: every frame, points file, obstacle mesh and state of REFERENCE
# is in DIR and the same.
same_run() {
    local f g n=0
    for f in "$1"/*.vdb "$1"/points/*.vdb; do
        g=$2/${f#"$1"/}
        [ -f "$g" ] || fail "$3: ${f#"$1"/} is missing"
        same_vdb "$f" "$g" || fail "$3: ${f#"$1"/} differs"
        n=$((n + 1))
    done
    for f in "$1"/*.ply "$1"/*.state; do
        g=$2/${f#"$1"/}
        cmp -s "$f" "$g" || fail "$3: ${f#"$1"/} differs or is missing"
        n=$((n + 1))
    done
    [ "$n" -ge 20 ] || fail "$3: only $n files compared"
    # the statistics but the wall times
    cmp -s <(sed 's/,"wallSeconds":[^}]*//' "$1"/*.stats.jsonl) \
        <(sed 's/,"wallSeconds":[^}]*//' "$2"/*.stats.jsonl) || fail "$3: the statistics differ"
}

cat >dam.json <<'JSON'
{
    "name": "mpi_dam",
    "particles": {"spacing": 0.0146},
    "container": {"min": [0, 0, 0], "max": [0.584, 0.4, 0.146]},
    "fluid": {
        "viscosity": 0.005, "speedOfSound": 30,
        "surfaceTension": {"model": "akinci2013", "coefficient": 0.5},
        "adhesion": 0.5
    },
    "fluidBlocks": [{"shape": "box", "min": [0, 0, 0], "max": [0.146, 0.292, 0.146]}],
    "obstacles": [
        {"shape": "sphere", "center": [0.3, 0.04, 0.073], "radius": 0.04},
        {"shape": "box", "min": [0.45, 0.0, 0.02], "max": [0.47, 0.12, 0.126],
         "motion": {"type": "oscillation", "direction": [1, 0, 0], "amplitude": 0.02,
                    "frequency": 4}}
    ],
    "time": {"fps": 60, "frames": 12}
}
JSON

"$sim" dam.json -o one -q >one.log || fail "one process: $(cat one.log)"
grep -q "12 frames" one.log || fail "one process: $(cat one.log)"
for n in 1 2 3 4; do
    run_mpi "$n" "$sim" dam.json -o "np$n" >"np$n.log" 2>&1 || fail "-np $n: $(cat "np$n.log")"
    [ "$n" = 1 ] || grep -q "$n processes" "np$n.log" || fail "-np $n: not on $n processes"
    same_run one "np$n" "-np $n"
done

# 3 processes for 5 frames, then 2 processes resume to the end.
run_mpi 3 "$sim" dam.json -o switch -q --frames 5 >/dev/null
run_mpi 2 "$sim" dam.json -o switch -q --resume >switch.log 2>&1 || fail "resume: $(cat switch.log)"
same_run one switch "3 then 2 processes"

# A process killed during the run: mpirun stops them all; what is left is complete, and
# --resume on 4 processes gives the same frames.
run_mpi 3 "$sim" dam.json -o killed -q >killed.log 2>&1 &
launcher=$!
for _ in $(seq 1200); do
    [ -f killed/dam_0004.state ] && break
    sleep 0.02
done
[ -f killed/dam_0004.state ] || fail "the run to kill did not get to frame 4"
victim=$(pgrep -f "^$sim dam.json -o killed" | tail -1) # a process of the run, not mpirun
[ -n "$victim" ] || fail "no process of the run to kill"
kill -9 "$victim"
status=0
wait "$launcher" || status=$?
[ "$status" != 0 ] || fail "the run with a killed process exited 0"
[ -f killed/dam_0012.state ] && fail "the run was not killed before its end"
for f in killed/*.vdb killed/points/*.vdb; do
    same_vdb "$f" "one/${f#killed/}" || fail "the killed run left ${f#killed/} incomplete"
done
run_mpi 4 "$sim" dam.json -o killed --resume >resume.log 2>&1 ||
    fail "resume after the kill: $(cat resume.log)"
grep -q "resuming dam at frame" resume.log || fail "did not resume: $(cat resume.log)"
! ls -a killed killed/points | grep -q 'tmp' || fail "temporary files left: $(ls -a killed)"
same_run one killed "killed, then resumed on 4"

# DFSPH: its solves' sums and decisions over the whole fluid, the same on 2 and 4 processes.
"$sim" dam.json -o dfsph1 -q --set pressure.solver=dfsph >/dev/null
for n in 2 4; do
    run_mpi "$n" "$sim" dam.json -o "dfsph$n" -q --set pressure.solver=dfsph >/dev/null
    same_run dfsph1 "dfsph$n" "DFSPH on $n processes"
done
# Its position form is refused on several processes (not bit-identical to one yet), with
# exit 2 and the key named, and nothing written.
set +e
run_mpi 2 "$sim" dam.json -o dfsphpos2 -q --set pressure.solver=dfsph \
    --set pressure.densityCorrection=position >dfsphpos2.log 2>&1
rc=$?
set -e
[ "$rc" -eq 2 ] || fail "the position form on 2 processes: exit $rc, not 2: $(cat dfsphpos2.log)"
grep -q '/pressure/densityCorrection: "position" runs on one process only' dfsphpos2.log ||
    fail "the position form on 2 processes: $(cat dfsphpos2.log)"
! ls dfsphpos2/*.vdb >/dev/null 2>&1 || fail "the refused position form wrote frames"

# Each process rasterises its slab's leaves from its particles and halo: the anisotropic
# kernel's halo reaches the furthest (its neighbourhoods, and with inflation theirs).
for opts in "output.surfaceKernel=anisotropic" \
    "output.surfaceKernel=anisotropic --set output.anisotropyInflation=-0.5"; do
    read -r -a set <<<"--set $opts --frames 6"
    "$sim" dam.json -o aniso1 -q "${set[@]}" >/dev/null
    for n in 2 3; do
        rm -rf "aniso$n"
        run_mpi "$n" "$sim" dam.json -o "aniso$n" -q "${set[@]}" >/dev/null
        same_run aniso1 "aniso$n" "--set $opts on $n processes"
    done
    rm -rf aniso1
done

# Sources, sinks and open faces: each process removes from its own particles, the lattice
# points any process's particles block are not emitted, the ids come out alike. A sink in the
# dam break's path, the faucet (a source over a glass) and the obstacle course (an open face).
sed 's/"obstacles": \[/"sinks": [{"shape": "box", "min": [0.5, 0, 0], "max": [0.584, 0.1, 0.146]}],\n    "obstacles": [/' \
    dam.json >sink.json
for run in "sink.json --frames 24" "$scenes/faucet.json --frames 10" \
    "$scenes/obstacle_course.json --frames 30 --set particles.spacing=0.03"; do
    read -r -a args <<<"$run"
    name=$(basename "${args[0]}" .json)
    "$sim" "${args[@]}" -o "flow1_$name" -q >/dev/null
    grep -q '"emitted":[1-9]\|"removed":[1-9]' "flow1_$name"/*.stats.jsonl ||
        fail "$name: nothing emitted or removed"
    for n in 2 3; do
        run_mpi "$n" "$sim" "${args[@]}" -o "flow${n}_$name" -q >/dev/null
        same_run "flow1_$name" "flow${n}_$name" "$name on $n processes"
    done
done
# Settling before frame 1 (time.settle) with the paddle standing still: the same on 2
# processes as alone.
settle=(--set time.settle=0.05 --set fluid.densityEquation=continuity --frames 6)
"$sim" dam.json -o settle1 -q "${settle[@]}" >/dev/null
run_mpi 2 "$sim" dam.json -o settle2 -q "${settle[@]}" >/dev/null
same_run settle1 settle2 "time.settle on 2 processes"
echo "mpi_sim: passed"
