#pragma once
/// @file SmallTmpfs.h  A full disk or a read-only folder for a tool under test, in one of two
/// ways (in_small_tmpfs.sh): a real small tmpfs in a private mount namespace (`unshare -r -m`,
/// no root needed, but refused in a chroot, many containers and CI runners), or the faultfs
/// shim (tests/support/faultfs), an LD_PRELOAD library that makes an ordinary folder fill up
/// or refuse writes like that tmpfs, and needs nothing of the machine.

#include <cstddef>
#include <filesystem>
#include <map>
#include <ostream>
#include <string>

namespace sph::test {

/// How the small disk is made.
enum class SmallDisk { Tmpfs, Shim };

/// Both ways, for INSTANTIATE_TEST_SUITE_P.
inline constexpr SmallDisk kSmallDisks[] = {SmallDisk::Tmpfs, SmallDisk::Shim};

/// "tmpfs" or "shim" (a test name's suffix).
std::string smallDiskName(SmallDisk disk);

/// For GoogleTest's messages: the name.
inline void PrintTo(SmallDisk disk, std::ostream* os) {
    *os << smallDiskName(disk);
}

/// Empty where @a disk works on this machine; else why not, in one line (for GTEST_SKIP).
/// The answer is measured once per process: `unshare -r -m true` for the tmpfs.
std::string smallDiskUnavailable(SmallDisk disk);

/// The shell line `in_small_tmpfs.sh SIZE MOUNT RESULT SETUP -- COMMAND`: COMMAND (a shell
/// line) sees a small disk of @a size ("1500k"; "ro": read-only) at @a mount holding a copy of
/// @a setup; @a result gets what @a mount held after. Its exit status is COMMAND's.
std::string inSmallTmpfs(SmallDisk disk, const std::string& size,
                         const std::filesystem::path& mount, const std::filesystem::path& result,
                         const std::filesystem::path& setup, const std::string& command);

/// The 4 KiB pages a file of @a bytes takes on a tmpfs (it allocates whole pages).
std::size_t tmpfsPages(std::size_t bytes);

/// The pages @a files (names and bytes, as fileContents gives them) take on a tmpfs.
std::size_t tmpfsPages(const std::map<std::string, std::string>& files);

} // namespace sph::test
