#include "SmallTmpfs.h"

#include "Commands.h"

#include <mutex>

#ifndef SPH_TMPFS_SCRIPT
#error "SPH_TMPFS_SCRIPT must name tests/support/in_small_tmpfs.sh"
#endif
#ifndef SPH_FAULTFS_LIB
#error "SPH_FAULTFS_LIB must name the faultfs shim (tests/support/faultfs)"
#endif

namespace sph::test {

std::string smallDiskName(SmallDisk disk) {
    return disk == SmallDisk::Tmpfs ? "tmpfs" : "shim";
}

std::string smallDiskUnavailable(SmallDisk disk) {
    static std::once_flag once;
    static std::string tmpfs, shim;
    std::call_once(once, [] {
        const CommandResult ns = runShell("unshare -r -m true");
        if (ns.exitCode != 0) {
            std::string why = ns.err.substr(0, ns.err.find('\n'));
            tmpfs = "no private mount namespace here (`unshare -r -m true`: " +
                    (why.empty() ? "exit " + std::to_string(ns.exitCode) : why) +
                    "); the shim variant checks the same";
        }
        if (!std::filesystem::exists(SPH_FAULTFS_LIB))
            shim = std::string("the faultfs shim is not built: ") + SPH_FAULTFS_LIB;
    });
    return disk == SmallDisk::Tmpfs ? tmpfs : shim;
}

std::string inSmallTmpfs(SmallDisk disk, const std::string& size,
                         const std::filesystem::path& mount, const std::filesystem::path& result,
                         const std::filesystem::path& setup, const std::string& command) {
    return "env SPH_SMALL_DISK=" + smallDiskName(disk) + " SPH_FAULTFS_LIB=" +
           quote(SPH_FAULTFS_LIB) + " sh " + quote(SPH_TMPFS_SCRIPT) + " " + size + " " +
           quote(mount.string()) + " " + quote(result.string()) + " " + quote(setup.string()) +
           " -- " + command;
}

std::size_t tmpfsPages(std::size_t bytes) {
    return (bytes + 4095) / 4096;
}

std::size_t tmpfsPages(const std::map<std::string, std::string>& files) {
    std::size_t pages = 0;
    for (const auto& [name, bytes] : files)
        pages += tmpfsPages(bytes.size());
    return pages;
}

} // namespace sph::test
