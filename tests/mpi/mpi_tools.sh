#!/usr/bin/env bash
# sph_surface and sph_render under mpirun (docs/parallel.md): the frames shared out among 1 to 4
# processes give the same meshes, pictures and video as one process alone, and a bad frame on
# one process is reported, fails the run (exit 2 on every process) and spares the other frames.
#   mpi_tools.sh SPH_SIM SPH_SURFACE SPH_RENDER SCENE WORKDIR
set -euo pipefail
sim=$1 surface=$2 render=$3 scene=$4 work=$5
source "$(dirname "$0")/mpirun_env.sh"
rm -rf "$work"
mkdir -p "$work"
cd "$work"
fail() { echo "mpi_tools: FAIL: $*" >&2; exit 1; }

"$sim" "$scene" -o frames -q --frames 7 --set particles.spacing=0.02 --no-points >/dev/null
"$surface" frames -o meshes1 >/dev/null
"$render" meshes1 -o pictures1 --size 160x90 --video one.mp4 -q
for n in 2 3 4; do
    run_mpi "$n" "$surface" frames -o "meshes$n" >"surface$n.log"
    grep -q "7 frames (0 failed).*$n processes" "surface$n.log" || fail "sph_surface -np $n: $(cat "surface$n.log")"
    for m in meshes1/*.ply; do
        cmp -s "$m" "meshes$n/$(basename "$m")" || fail "sph_surface -np $n: $(basename "$m") differs"
    done
    run_mpi "$n" "$render" meshes1 -o "pictures$n" --size 160x90 --video "video$n.mp4" >"render$n.log"
    grep -q "7 pictures" "render$n.log" || fail "sph_render -np $n: $(cat "render$n.log")"
    for p in pictures1/*.png; do
        cmp -s "$p" "pictures$n/$(basename "$p")" || fail "sph_render -np $n: $(basename "$p") differs"
    done
    [ "$(ls "pictures$n" | wc -l)" = 7 ] || fail "sph_render -np $n: not 7 pictures"
    # The decoded pictures (x264's bitstream depends on the threads ffmpeg gets).
    cmp -s <(ffmpeg -v error -i one.mp4 -f framemd5 -) \
        <(ffmpeg -v error -i "video$n.mp4" -f framemd5 -) || fail "sph_render -np $n: the video differs"
done

# --compare: one table and one compare.json, in the frames' order, whoever meshed each frame.
"$surface" frames -o compare1 --compare >/dev/null
run_mpi 3 "$surface" frames -o compare3 --compare >/dev/null
diff <(grep -v seconds compare1/compare.json) <(grep -v seconds compare3/compare.json) >/dev/null ||
    fail "sph_surface --compare -np 3: compare.json differs"

# A corrupt frame: the process that meets it names it; the run exits 2; the rest are meshed.
mkdir bad
cp frames/*.vdb bad/
fourth=$(basename frames/*_0004.vdb)
head -c 300 "frames/$fourth" >"bad/$fourth"
status=0
run_mpi 3 "$surface" bad -o badmeshes >bad.log 2>&1 || status=$?
[ "$status" = 2 ] || fail "a corrupt frame under -np 3: exit $status, not 2: $(cat bad.log)"
grep -q "7 frames (1 failed)" bad.log || fail "not 1 of 7 failed: $(cat bad.log)"
grep -q "$fourth: not a readable VDB file" bad.log || fail "the corrupt frame is not named: $(cat bad.log)"
[ "$(ls badmeshes | wc -l)" = 6 ] || fail "not the 6 good meshes: $(ls badmeshes)"
[ -z "$(ls badmeshes | grep -v '\.ply$' || true)" ] || fail "left behind: $(ls badmeshes)"

# A bad option: said once (by the first process), exit status of the option error everywhere.
status=0
run_mpi 3 "$surface" frames -o x --mesher nope >opt.log 2>&1 || status=$?
[ "$status" != 0 ] || fail "a bad --mesher under -np 3 succeeded"
[ "$(grep -c "mesher" opt.log)" = 1 ] || fail "the option error is not said once: $(cat opt.log)"
echo "mpi_tools: passed"
