/// @file VdbFile.cc

#include "volume/VdbFile.h"

#include "volume/Rasterize.h"

#include <openvdb/io/Archive.h>

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace sph::volume {

namespace {

/// openvdb::io::File::write neither reports failed writes nor lets us flush and check the
/// stream; the archive's protected stream writer does both through a stream we own.
class CheckedArchive : public openvdb::io::Archive {
public:
    CheckedArchive() {
        setCompression(openvdb::io::Archive::hasBloscCompression()
                           ? (openvdb::io::COMPRESS_BLOSC | openvdb::io::COMPRESS_ACTIVE_MASK)
                           : (openvdb::io::COMPRESS_ZIP | openvdb::io::COMPRESS_ACTIVE_MASK));
    }
    /// Writes a seekable file (with grid offsets, as io::File does) to `os`.
    void writeTo(std::ostream& os, const openvdb::GridCPtrVec& grids,
                 const openvdb::MetaMap& meta) const {
        openvdb::io::Archive::write(os, grids, /*seekable=*/true, meta);
    }
};

std::string reason(const char* what, int err) {
    std::ostringstream msg;
    msg << what;
    if (err != 0)
        msg << ": " << std::strerror(err);
    return msg.str();
}

} // namespace

std::string temporaryPath(const std::string& path) {
    return path + ".tmp." + std::to_string(long(::getpid()));
}

std::uint64_t writeVdbAtomically(const std::string& path, const openvdb::GridCPtrVec& grids,
                                 const openvdb::MetaMap& meta) {
    initializeOpenVdb();
    const std::string tmp = temporaryPath(path);
    auto fail = [&](const std::string& why) -> void {
        std::remove(tmp.c_str());
        throw IoError(path + ": cannot write frame file: " + why);
    };
    try {
        errno = 0;
        std::ofstream os(tmp, std::ios_base::out | std::ios_base::binary | std::ios_base::trunc);
        if (!os)
            fail(reason("cannot create the temporary file", errno));
        CheckedArchive archive;
        errno = 0;
        archive.writeTo(os, grids, meta);
        os.flush();
        if (!os)
            fail(reason("write failed", errno));
        errno = 0;
        os.close();
        if (!os)
            fail(reason("closing the file failed", errno));
    } catch (const IoError&) {
        throw;
    } catch (const std::exception& e) {
        fail(std::string("write failed: ") + e.what());
    }
    // Flush the data to disk before the rename, so that a crash or power loss right after
    // cannot leave an empty file under the final name.
    if (const int fd = ::open(tmp.c_str(), O_RDONLY | O_CLOEXEC); fd >= 0) {
        const bool synced = ::fsync(fd) == 0;
        const int err = errno;
        ::close(fd);
        if (!synced)
            fail(reason("fsync failed", err));
    }
    std::error_code ec;
    const std::uint64_t bytes = std::filesystem::file_size(tmp, ec);
    if (ec)
        fail("cannot stat the temporary file: " + ec.message());
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        fail(reason("cannot rename the temporary file into place", errno));
    }
    return bytes;
}

} // namespace sph::volume
