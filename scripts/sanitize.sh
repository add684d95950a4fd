#!/usr/bin/env bash
# Builds sphvdb with sanitizers and runs the tests under them (docs/robustness.md, Sanitizers).
#   sanitize.sh asan   AddressSanitizer + LeakSanitizer + UBSan in build-asan/: the whole suite
#                      but the labels `dcc` and `physics`
#   sanitize.sh tsan   ThreadSanitizer in build-tsan/: the test programs that run parallel code,
#                      against a oneTBB built from Debian's source with -fsanitize=thread
#   sanitize.sh [all]  both
# Exits non-zero on a failed test or on any sanitizer report, also one written by a child
# process (a CLI tool under test) whose exit status the test did not look at.
# Environment: SPH_JOBS (default nproc), CCACHE_DIR, SPH_TSAN_TBB (a prefix holding a
# TSan-instrumented oneTBB; default: built once into ~/.cache/sphvdb/).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
mode=${1:-all}
case "$mode" in
    asan | tsan | all) ;;
    *)
        echo "usage: sanitize.sh [asan|tsan|all]" >&2
        exit 2
        ;;
esac
jobs=${SPH_JOBS:-$(nproc)}
export CCACHE_DIR=${CCACHE_DIR:-$HOME/.cache/ccache}
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$root}
# These builds carry debug info (-g1), for which ccache by default hashes the build folder: a
# clone in another folder missed every object (the warm CI run of ccce282). Not hashing it
# only leaves the debug info's compilation folder that of the first clone.
export CCACHE_NOHASHDIR=${CCACHE_NOHASHDIR:-true}
supp=$root/tests/sanitizers

# The test programs with parallel code (TBB loops, the viewer's loader thread, sph_surface
# and sph_render under their CLI tests). The others are single-threaded and stay with asan.
# test_solver_physics is not among them: its validation runs (sloshing, dam break, resting
# column: 132, 75 and more seconds each under TSan) go through the same parallel loops as
# test_solver_determinism, test_solver_conservation and test_solver_forces, which TSan runs;
# the release stage runs it. Nor is test_solver_dfsph: its solver's parallel loops and block
# sums are those of test_solver_determinism's DFSPH run. Nor is test_sph_sim_cli: it checks processes and files (kill -9 and --resume,
# full disks, locks), and the threads inside sph_sim are the solver's and the rasteriser's
# loops that the solver and volume tests run under TSan; under TSan its runs took 380 of the
# stage's 560 test-seconds (docs/robustness.md). Release and asan run it.
tsan_targets=(
    test_solver_neighborgrid test_solver_forces test_solver_timestep test_solver_conservation
    test_solver_determinism test_solver_movingobstacles test_solver_flow
    test_volume test_whitewater
    sph_surfacing_tests TestRender TestRenderTools
)

# The tests that create an OpenGL context (EGL or GLFW under Xvfb).
gl_tests='^([A-Za-z]+/)?(OffscreenRender|RenderSequence|SphRender|SphRenderOutputs|SphView|SphViewVdb|SphRenderAndView|CorruptMeshes)\.'

# Each line with the seconds since the script started, so that CI shows what takes long.
log() { echo "sanitize.sh: [${SECONDS} s] $*"; }

as_root() {
    if [ "$(id -u)" -eq 0 ]; then
        "$@"
    elif command -v sudo >/dev/null 2>&1; then
        sudo "$@"
    else
        echo "sanitize.sh: need root or sudo for: $*" >&2
        exit 1
    fi
}

# configure BUILD SANITIZERS [cmake args...]
configure() {
    local build=$1 sanitizers=$2
    shift 2
    # Without MPI: Open MPI's own allocations would be reported, and the mpi tests check
    # processes and files, which the release stage runs.
    cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DSPH_SANITIZE="$sanitizers" \
        -DSPH_BUILD_BENCH=OFF -DSPH_MPI=OFF "$@" >"$build/sanitize-configure.log" 2>&1 ||
        {
            cat "$build/sanitize-configure.log" >&2
            exit 1
        }
}

# run_ctest BUILD REPORTS_DIR [ctest args...]: ctest, then fail on any report file.
run_ctest() {
    local build=$1 reports=$2 status=0
    shift 2
    (cd "$build" && ctest --output-on-failure -j "$jobs" --timeout 900 "$@") || status=$?
    if compgen -G "$reports/*" >/dev/null; then
        for f in "$reports"/*; do
            echo "=== sanitizer report $f"
            cat "$f"
        done
        echo "sanitize.sh: $(ls "$reports" | wc -l) sanitizer report(s) in $reports" >&2
        status=1
    fi
    return $status
}

run_asan() {
    local build=$root/build-asan reports=$root/build-asan/sanitizer-reports
    log "asan: configure and build $build"
    mkdir -p "$build"
    configure "$build" "address,undefined"
    cmake --build "$build" -j "$jobs"
    log "asan: built"
    rm -rf "$reports" && mkdir -p "$reports"
    # log_path: every process (the tools the CLI tests start too) writes its report to its
    # own file, which run_ctest checks. detect_leaks: LeakSanitizer at exit of every process.
    export ASAN_OPTIONS="halt_on_error=1:abort_on_error=1:detect_leaks=1:print_stacktrace=1:\
detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1:\
log_path=$reports/asan"
    export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0"
    export UBSAN_OPTIONS="halt_on_error=1:abort_on_error=1:print_stacktrace=1:\
log_path=$reports/ubsan"
    # dcc: Blender and python3-openvdb reading the frames; our code in it (sph_sim and
    # sph_surface writing them) is run by the tools and surfacing tests as well.
    # physics: test_solver_physics, validation runs of the same step (sloshing, dam breaks, a
    # resting column, a pool in a mesh glass) that the determinism, conservation, force,
    # shape and moving-obstacle tests run under ASan in seconds; under ASan they took 20 to
    # 208 s each and most of the stage (docs/robustness.md). The release stage runs them.
    # ChangingCount.OneAndTwoThreadsBitIdentical (34 s under ASan) runs the flow scene twice to
    # compare thread counts, which is TSan's part; ASan sees the same code in the other flow
    # tests.
    # Dfsph.PositionCorrectionDoesNotFeed... runs a closed tank for seconds: 10 s in the
    # release suite, 250 s under ASan (2026-12-24); the position form's code is instrumented
    # by Determinism.DfsphPositionCorrectionOneAndTwoThreadsBitIdentical here.
    log "asan: ctest (all but labels dcc and physics, the GL tests, the flow's thread test and the position form's closed tank)"
    run_ctest "$build" "$reports" -LE 'dcc|physics' \
        -E "$gl_tests|^ChangingCount\.OneAndTwoThreads|^Dfsph\.PositionCorrectionDoesNotFeed"
    # The tests that make a GL context (Mesa llvmpipe through EGL) again without LeakSanitizer:
    # every such process has two indirect leaks of 56 bytes allocated by uninstrumented code
    # (the frame-pointer unwinder stops at once, the caller's address lies in no loaded
    # module by exit) and none with fast_unwind_on_malloc=0; ASan and UBSan stay on.
    # docs/robustness.md, Sanitizers, says what is known.
    # One at a time (-j 1, after run_ctest's -j): two instrumented sph_view runs under
    # `xvfb-run -a` at once once failed in xvfb-run's own clean-up ("problem while cleaning up
    # temporary directory", its exit status 5 in place of the program's).
    log "asan: ctest (the GL tests, detect_leaks=0, one at a time)"
    ASAN_OPTIONS="${ASAN_OPTIONS/detect_leaks=1/detect_leaks=0}" \
        run_ctest "$build" "$reports" -LE 'dcc|physics' -R "$gl_tests" -j 1
    log "asan: ctest done"
    unset ASAN_OPTIONS LSAN_OPTIONS UBSAN_OPTIONS
}

# policy_repos VERSION: "URI SUITE COMPONENT" of each repository serving libtbb-dev VERSION.
policy_repos() {
    apt-cache policy libtbb-dev |
        awk -v v="$1" '$1 == "***" && $2 == v { on = 1; next }
                       on && $NF == "Packages" { split($3, s, "/"); print $2, s[1], s[2]; next }
                       on && $1 ~ /^[0-9]+$/ && NF == 2 { next }
                       { on = 0 }'
}

# Sets tbb_prefix to the prefix of a TSan-instrumented oneTBB of the installed libtbb-dev's
# version, building it from Debian's source package on first use. Without it every TBB task
# is a "race": the hand-off between threads happens inside the uninstrumented libtbb.so.
# It runs in the caller's shell, not in a command substitution: there a slip (an unbound
# variable in an EXIT trap, say) printed its message and the script carried on.
tsan_tbb() {
    local pkg version gcc prefix
    pkg=$(dpkg-query -W -f='${source:Package}' libtbb-dev)
    version=$(dpkg-query -W -f='${source:Version}' libtbb-dev)
    gcc=$(c++ -dumpfullversion)
    prefix=${SPH_TSAN_TBB:-$HOME/.cache/sphvdb/$pkg-$version-tsan-gcc$gcc}
    if [ -f "$prefix/lib/cmake/TBB/TBBConfig.cmake" ]; then
        tbb_prefix=$prefix
        return
    fi
    log "tsan: building $pkg $version with -fsanitize=thread into $prefix" >&2
    local work
    work=$(mktemp -d)
    # The folder's name goes into the trap now: the local variable is gone when it runs (the
    # trap belongs to run_tsan's subshell).
    # shellcheck disable=SC2064
    trap "rm -rf $(printf '%q' "$work")" EXIT
    # The deb-src twins of the repositories that serve the installed version, in a private
    # apt configuration: the system's sources are left alone, no root needed.
    local repos
    repos=$(policy_repos "$version")
    if [ -z "$repos" ]; then
        as_root apt-get update -q >&2
        repos=$(policy_repos "$version")
    fi
    [ -n "$repos" ] || {
        echo "sanitize.sh: no repository serves $pkg $version (apt-cache policy libtbb-dev)" >&2
        exit 1
    }
    mkdir -p "$work/lists/partial" "$work/cache/archives/partial" "$work/src"
    echo "$repos" | awk '{ print "deb-src", $1, $2, $3 }' >"$work/sources.list"
    local apt=(-q -o "Dir::Etc::SourceList=$work/sources.list" -o "Dir::Etc::SourceParts=-"
        -o "Dir::State::Lists=$work/lists" -o "Dir::Cache=$work/cache"
        -o "APT::Sandbox::User=$(id -un)")
    apt-get "${apt[@]}" update >&2
    (cd "$work/src" && apt-get "${apt[@]}" source --download-only "$pkg=$version" >&2)
    dpkg-source -x "$work/src/${pkg}_${version#*:}.dsc" "$work/tbb" >&2
    # Its build log is long (GCC warns that TSan does not model atomic_thread_fence): shown
    # only if the build fails.
    if ! (CCACHE_BASEDIR=$work cmake -S "$work/tbb" -B "$work/build" \
        -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER_LAUNCHER=ccache \
        -DCMAKE_INSTALL_PREFIX="$prefix" -DTBB_SANITIZE=thread -DTBB_TEST=OFF \
        -DTBBMALLOC_BUILD=OFF -DTBB_STRICT=OFF &&
        CCACHE_BASEDIR=$work cmake --build "$work/build" -j "$jobs" &&
        mkdir -p "$(dirname "$prefix")" &&
        cmake --install "$work/build" --prefix "$prefix.tmp$$") >"$work/build.log" 2>&1; then
        cat "$work/build.log" >&2
        echo "sanitize.sh: building the TSan oneTBB failed (log above)" >&2
        exit 1
    fi
    # Complete or absent, also when two runs race: moved into place in one rename.
    if ! mv -T "$prefix.tmp$$" "$prefix" 2>/dev/null; then
        rm -rf "$prefix.tmp$$"
        [ -f "$prefix/lib/cmake/TBB/TBBConfig.cmake" ]
    fi
    rm -rf "$work"
    trap - EXIT
    tbb_prefix=$prefix
}

run_tsan() {
    local build=$root/build-tsan reports=$root/build-tsan/sanitizer-reports tbb tbb_prefix=
    tsan_tbb
    tbb=$tbb_prefix
    log "tsan: configure and build $build (oneTBB from $tbb)"
    mkdir -p "$build"
    configure "$build" thread -DCMAKE_PREFIX_PATH="$tbb" -DTBB_DIR="$tbb/lib/cmake/TBB"
    cmake --build "$build" -j "$jobs" --target "${tsan_targets[@]}"
    log "tsan: built"
    # The executables must load the instrumented libtbb, also for libopenvdb.so's calls.
    if ! ldd "$build/tests/solver/test_solver_determinism" | grep -F "$tbb/lib/libtbb.so" >/dev/null
    then
        echo "sanitize.sh: build-tsan does not link $tbb/lib/libtbb.so" >&2
        exit 1
    fi
    rm -rf "$reports" && mkdir -p "$reports"
    # ignore_noninstrumented_modules: interceptor calls (malloc, memcpy, pthread) made inside
    # uninstrumented libraries (Mesa's llvmpipe threads, libopenvdb) are not checked; every
    # access made by our code still is.
    export TSAN_OPTIONS="halt_on_error=1:abort_on_error=1:second_deadlock_stack=1:\
ignore_noninstrumented_modules=1:suppressions=$supp/tsan.supp:print_suppressions=0:\
log_path=$reports/tsan"
    # Programs not in tsan_targets are registered but not built: skip them (_NOT_BUILT). Of
    # the flow and moving-obstacle programs, TSan runs the tests that compare thread counts
    # and the short ones; the restore, sink, open-face, bad-state and stirring tests (146 of
    # its test-seconds in the cold run of ccce282) run single-threaded checks that release and
    # ASan make.
    log "tsan: ctest (${tsan_targets[*]})"
    run_ctest "$build" "$reports" -LE dcc -E '_NOT_BUILT$|^ChangingCount\.(RestoredRun|BadStates)|^Sink\.|^OpenFace\.|^MovingObstacle\.RotatingPaddle'
    log "tsan: ctest done"
    unset TSAN_OPTIONS
}

# dpkg-dev (dpkg-source) and xz-utils unpack the oneTBB source package for tsan.
[ "$mode" = asan ] || export SPH_EXTRA_PACKAGES="${SPH_EXTRA_PACKAGES:-} dpkg-dev xz-utils"
"$root/scripts/install-deps.sh"
# Each part in a subshell with errexit of its own (a function called as `f || ...` would run
# with errexit off), so that `all` still runs tsan after asan failed.
status=0
set +e
if [ "$mode" != tsan ]; then
    (set -e; run_asan)
    asan_status=$?
    [ $asan_status -eq 0 ] || { log "asan FAILED"; status=1; }
fi
if [ "$mode" != asan ]; then
    (set -e; run_tsan)
    tsan_status=$?
    [ $tsan_status -eq 0 ] || { log "tsan FAILED"; status=1; }
fi
set -e
log "asan and tsan done"
[ $status -ne 0 ] || log "passed ($mode): tests green, no sanitizer reports"
exit $status
