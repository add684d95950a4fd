#!/bin/sh
# in_small_tmpfs.sh SIZE MOUNTPOINT RESULT_DIR SETUP_DIR -- COMMAND...
# Runs COMMAND with a small disk of SIZE ("1500k", "2m"; "ro": read-only) at MOUNTPOINT, which
# starts with a copy of SETUP_DIR's contents; then copies what it holds to RESULT_DIR and exits
# with COMMAND's status. SPH_SMALL_DISK says how the disk is made:
#   tmpfs  a tmpfs mounted in a private mount namespace (`unshare -r -m`, root or an ordinary
#          user alike; refused where no namespace can be made: a chroot, many containers)
#   shim   MOUNTPOINT stays an ordinary folder; COMMAND and every program it starts run with
#          the faultfs shim ($SPH_FAULTFS_LIB) preloaded, which fills up at SIZE the way the
#          tmpfs does (whole 4 KiB pages) or refuses every change with EROFS. No privilege.
set -eu
mode=${SPH_SMALL_DISK:-tmpfs}
if [ "$mode" = tmpfs ] && [ "${SPH_IN_NAMESPACE:-}" != 1 ]; then
    SPH_IN_NAMESPACE=1 exec unshare -r -m sh "$0" "$@"
fi
size=$1 mnt=$2 result=$3 setup=$4
shift 5
readonly=0
if [ "$size" = ro ]; then readonly=1; size=16m; fi
mkdir -p "$mnt" "$result"
status=0
case $mode in
tmpfs)
    mount -t tmpfs -o size="$size" tmpfs "$mnt"
    cp -a "$setup"/. "$mnt"/
    # A read-only mount rather than a read-only tmpfs: an ordinary user's namespace may not
    # remount the tmpfs itself ("bad option"); writes fail with EROFS either way.
    if [ "$readonly" = 1 ]; then mount -o remount,bind,ro "$mnt"; fi
    "$@" || status=$?
    ;;
shim)
    [ -f "${SPH_FAULTFS_LIB:-}" ] || { echo "in_small_tmpfs.sh: no faultfs shim at '${SPH_FAULTFS_LIB:-}'" >&2; exit 125; }
    # A fresh disk each time, as a new tmpfs is.
    rm -rf "$mnt"
    mkdir -p "$mnt"
    cp -a "$setup"/. "$mnt"/
    # SIZE in 4 KiB pages, rounded up as tmpfs rounds its size option.
    bytes=$(echo "$size" | awk '{ n = $0 + 0; u = tolower(substr($0, length($0)));
        m = (u == "k") ? 1024 : (u == "m") ? 1048576 : (u == "g") ? 1073741824 : 1;
        printf "%.0f", n * m }')
    pages=$(( (bytes + 4095) / 4096 ))
    root=$(cd "$mnt" && pwd -P)
    # A sanitizer runtime wants to be the first library loaded; the shim goes before it and
    # passes every call on, so the check is off (the interceptors still run).
    asan=${ASAN_OPTIONS:-}
    [ -z "$asan" ] || asan="$asan:verify_asan_link_order=0"
    if [ "$readonly" = 1 ]; then
        env LD_PRELOAD="$SPH_FAULTFS_LIB${LD_PRELOAD:+ $LD_PRELOAD}" SPH_FAULTFS_ROOT="$root" \
            SPH_FAULTFS_RO=1 ${asan:+ASAN_OPTIONS="$asan"} "$@" || status=$?
    else
        env LD_PRELOAD="$SPH_FAULTFS_LIB${LD_PRELOAD:+ $LD_PRELOAD}" SPH_FAULTFS_ROOT="$root" \
            SPH_FAULTFS_PAGES="$pages" ${asan:+ASAN_OPTIONS="$asan"} "$@" || status=$?
    fi
    ;;
*)
    echo "in_small_tmpfs.sh: SPH_SMALL_DISK must be tmpfs or shim, not '$mode'" >&2
    exit 125
    ;;
esac
cp -a "$mnt"/. "$result"/
exit "$status"
