#!/usr/bin/env bash
# Installs the Debian 12 packages sphvdb needs, only those that are missing.
# Works as root (minimal Debian: no sudo) and as a user with sudo.
#   install-deps.sh           what building and the main job need
#   install-deps.sh --tests   that plus what the test suite needs (Blender, python3-openvdb)
#   install-deps.sh --fuzz    that plus clang and its sanitizer runtimes (scripts/fuzz.sh)
# (options combine)
set -euo pipefail

packages=(
    # toolchain
    g++ make cmake ccache pkg-config ca-certificates
    # libraries
    libopenvdb-dev libboost-iostreams-dev libtbb-dev libeigen3-dev libassimp-dev
    nlohmann-json3-dev libcli11-dev libgtest-dev libgmock-dev googletest libbenchmark-dev
    # rendering (headless EGL through Mesa, GLFW window under Xvfb, PNG, video)
    libglfw3-dev libegl-dev libgl-dev libgl1-mesa-dri libepoxy-dev libpng-dev ffmpeg xvfb xauth
    # the tools on several processes (mpirun; docs/parallel.md); the build works without it
    openmpi-bin libopenmpi-dev
)
for option in "$@"; do
    case "$option" in
        --tests)
            packages+=(
                # checks of the VDB files from Python (tests/dcc)
                python3 python3-openvdb python3-numpy
                # DCC checks (tests/dcc): Blender imports and renders the frames headless
                blender
            )
            ;;
        --fuzz)
            # libFuzzer, ASan and UBSan come with clang's runtime library package
            packages+=(clang libclang-rt-14-dev)
            ;;
        *)
            echo "install-deps: unknown option $option (--tests, --fuzz)" >&2
            exit 2
            ;;
    esac
done
if [ -n "${SPH_EXTRA_PACKAGES:-}" ]; then
    read -r -a extra <<<"$SPH_EXTRA_PACKAGES"
    packages+=("${extra[@]}")
fi

missing=()
for p in "${packages[@]}"; do
    status=$(dpkg-query -W -f='${db:Status-Status}' "$p" 2>/dev/null || true)
    [ "$status" = "installed" ] || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "install-deps: installing ${missing[*]}"
if [ "$(id -u)" -eq 0 ]; then
    as_root=()
elif command -v sudo >/dev/null 2>&1; then
    as_root=(sudo)
else
    echo "install-deps: need root or sudo to install: ${missing[*]}" >&2
    exit 1
fi
export DEBIAN_FRONTEND=noninteractive
"${as_root[@]}" apt-get update -q
"${as_root[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
