#include "VdbIO.h"

#include "Errors.h"

#include <openvdb/io/Archive.h>
#include <openvdb/io/DelayedLoadMetadata.h>
#include <openvdb/io/GridDescriptor.h>
#include <openvdb/io/io.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <ios>
#include <mutex>
#include <new>
#include <sstream>

namespace sph::surfacing {

namespace {

void initializeOnce() {
    static std::once_flag flag;
    std::call_once(flag, [] {
        openvdb::initialize();
        // We never delay-load, and OpenVDB 10's reader of the per-grid "__delayedload"
        // metadata trusts the sizes inside it (it resizes to a count from the file and
        // decompresses into it). Unregistered, it is read as opaque bytes of a checked size
        // and dropped; grids read the same without it.
        openvdb::io::DelayedLoadMetadata::unregisterType();
    });
}

/// The structural problem found by Walker, as the part of the message after the file name.
struct Malformed {
    std::string what;
};

/// Walks the parts of a frame file that OpenVDB sizes its allocations from (header, metadata,
/// grid descriptors, the grid's own metadata) and checks every count and length against the
/// bytes left in the file, before OpenVDB reads them.
class Walker {
public:
    Walker(std::istream& is, std::uint64_t size) : mIs(is), mSize(size) {}

    std::uint64_t pos() const { return mPos; }
    std::uint64_t left() const { return mSize - mPos; }

    void seek(std::uint64_t pos, const std::string& what) {
        if (pos > mSize)
            fail(what + " at byte " + std::to_string(pos) + ", past the end of the file (" +
                 std::to_string(mSize) + " bytes)");
        mIs.seekg(std::streamoff(pos));
        mPos = pos;
    }
    void bytes(void* out, std::uint64_t n, const std::string& what) {
        if (n > left())
            fail(what + ": " + std::to_string(n) + " bytes at byte " + std::to_string(mPos) +
                 ", past the end of the file (" + std::to_string(mSize) + " bytes; truncated?)");
        mIs.read(static_cast<char*>(out), std::streamsize(n));
        mPos += n;
    }
    void skip(std::uint64_t n, const std::string& what) {
        if (n > left())
            fail(what + ": " + std::to_string(n) + " bytes at byte " + std::to_string(mPos) +
                 ", past the end of the file (" + std::to_string(mSize) + " bytes; truncated?)");
        seek(mPos + n, what);
    }
    template <typename T> T value(const std::string& what) {
        T v;
        bytes(&v, sizeof(T), what);
        return v;
    }
    std::string string(const std::string& what) {
        const auto n = value<std::uint32_t>(what + " length");
        if (n > left())
            fail(what + ": length " + std::to_string(n) + " at byte " + std::to_string(mPos - 4) +
                 " runs past the end of the file (" + std::to_string(mSize) + " bytes)");
        std::string s(n, '\0');
        bytes(s.data(), n, what);
        return s;
    }

    /// A MetaMap (MetaMap::readMeta): count, then name, type name, byte size and value each.
    void metaMap(const std::string& where) {
        const auto count = value<std::uint32_t>(where + " metadata count");
        // Each entry needs at least 12 bytes (three lengths).
        if (std::uint64_t(count) * 12 > left())
            fail(where + " metadata: " + std::to_string(count) + " entries cannot fit in the " +
                 std::to_string(left()) + " bytes left");
        for (std::uint32_t i = 0; i < count; ++i) {
            const std::string name = string(where + " metadata name");
            const std::string what = where + " metadata '" + printable(name) + "'";
            if (name.empty())
                fail(what + ": empty name");
            const std::string type = string(what + " type");
            const auto size = value<std::uint32_t>(what + " size");
            if (const std::uint32_t fixed = fixedSize(type); fixed && size != fixed)
                fail(what + " of type " + printable(type) + ": size " + std::to_string(size) +
                     ", expected " + std::to_string(fixed));
            skip(size, what);
        }
    }

    [[noreturn]] static void fail(const std::string& what) { throw Malformed{what}; }

    static std::string printable(const std::string& s) {
        std::string out;
        for (char c : s.substr(0, 64))
            out += (c >= 32 && c < 127) ? c : '?';
        return s.size() > 64 ? out + "..." : out;
    }

private:
    /// The value size of the metadata types whose reader ignores the stored size.
    static std::uint32_t fixedSize(const std::string& type) {
        static const std::pair<const char*, std::uint32_t> kSizes[] = {
            {"bool", 1},   {"int32", 4},  {"int64", 8},  {"float", 4},   {"double", 8},
            {"vec2i", 8},  {"vec2s", 8},  {"vec2d", 16}, {"vec3i", 12},  {"vec3s", 12},
            {"vec3d", 24}, {"vec4i", 16}, {"vec4s", 16}, {"vec4d", 32},  {"mat4s", 64},
            {"mat4d", 128}};
        for (const auto& [name, size] : kSizes)
            if (type == name)
                return size;
        return 0;
    }

    std::istream& mIs;
    std::uint64_t mSize;
    std::uint64_t mPos = 0;
};

/// Reads one grid of a seekable VDB file from a stream we own, so that the stream can throw
/// on the first short read (io::File keeps its stream to itself, and OpenVDB's node readers
/// do not check the stream, so on a corrupt count they would loop on a failed stream).
class FrameArchive : public openvdb::io::Archive {
public:
    struct Found {
        openvdb::io::GridDescriptor descriptor;
        bool found = false;
        std::string names; // every grid in the file, for the message when not found
    };

    /// Header, file metadata and descriptors; @a walker has checked them already.
    Found open(std::istream& is, const std::string& gridName) {
        readHeader(is); // (its result only says whether the file's UUID changed)
        mMeta = std::make_shared<openvdb::io::StreamMetadata>();
        mMeta->setSeekable(true);
        openvdb::io::setStreamMetadataPtr(is, mMeta, /*transfer=*/false);
        setFormatVersion(is);
        setLibraryVersion(is);
        setDataCompression(is);
        openvdb::MetaMap fileMeta;
        fileMeta.readMeta(is);
        Found f;
        const std::int32_t count = readGridCount(is);
        for (std::int32_t i = 0; i < count; ++i) {
            openvdb::io::GridDescriptor gd;
            gd.read(is);
            f.names += (f.names.empty() ? "" : ", ") + gd.gridName();
            if (!f.found && gd.gridName() == gridName) {
                f.descriptor = gd;
                f.found = true;
            }
            gd.seekToEnd(is);
        }
        return f;
    }

    /// The grid of @a gd, read into @a grid (made by GridBase::createGrid of its type).
    void read(std::istream& is, const openvdb::io::GridDescriptor& gd,
              const openvdb::GridBase::Ptr& grid) {
        grid->setSaveFloatAsHalf(gd.saveFloatAsHalf());
        gd.seekToGrid(is);
        Archive::readGrid(grid, gd, is);
    }

    using Archive::fileVersion;
    using Archive::inputHasGridOffsets;

private:
    openvdb::io::StreamMetadata::Ptr mMeta;
};

/// Checks the file's structure up to the grid's own metadata; returns nothing, throws
/// Malformed. Mirrors Archive::readHeader, MetaMap::readMeta and GridDescriptor::read.
void walkStructure(std::istream& is, std::uint64_t size, const std::string& gridName) {
    Walker w(is, size);
    if (w.value<std::int64_t>("header") != openvdb::OPENVDB_MAGIC)
        Walker::fail("not a VDB file (no VDB magic number)");
    const auto version = w.value<std::uint32_t>("header");
    if (version < openvdb::OPENVDB_FILE_VERSION_NODE_MASK_COMPRESSION ||
        version > openvdb::OPENVDB_FILE_VERSION) {
        Walker::fail("file format version " + std::to_string(version) + " is not supported (" +
                     std::to_string(openvdb::OPENVDB_FILE_VERSION_NODE_MASK_COMPRESSION) + " to " +
                     std::to_string(openvdb::OPENVDB_FILE_VERSION) + ")");
    }
    w.skip(8, "header"); // library major and minor version
    const char hasOffsets = w.value<char>("header");
    if (!hasOffsets)
        Walker::fail("a VDB stream without grid offsets (written by io::Stream); only "
                     "seekable files (io::File) are read");
    w.skip(36, "header"); // UUID
    w.metaMap("file");
    const auto count = w.value<std::int32_t>("grid count");
    if (count < 0 || std::uint64_t(count) * 36 > w.left())
        Walker::fail("grid count " + std::to_string(count) + " cannot fit in the " +
                     std::to_string(w.left()) + " bytes left");
    bool found = false;
    std::uint64_t gridPos = 0, endPos = 0;
    for (std::int32_t i = 0; i < count; ++i) {
        const std::string unique = w.string("grid descriptor name");
        const std::string what = "grid descriptor '" + Walker::printable(unique) + "'";
        const std::string type = w.string(what + " type");
        w.string(what + " instance parent");
        const auto gp = w.value<std::int64_t>(what + " offsets");
        const auto bp = w.value<std::int64_t>(what + " offsets");
        const auto ep = w.value<std::int64_t>(what + " offsets");
        if (ep > 0 && std::uint64_t(ep) > size)
            Walker::fail(what + ": the grid ends at byte " + std::to_string(ep) +
                         ", past the end of the file (" + std::to_string(size) +
                         " bytes; truncated?)");
        if (gp < 0 || bp < gp || ep < bp || std::uint64_t(gp) < w.pos())
            Walker::fail(what + ": grid offsets " + std::to_string(gp) + ", " +
                         std::to_string(bp) + ", " + std::to_string(ep) +
                         " are not in order inside the file (" + std::to_string(size) +
                         " bytes)");
        if (!found && openvdb::io::GridDescriptor::stripSuffix(unique) == gridName) {
            found = true;
            gridPos = std::uint64_t(gp);
            endPos = std::uint64_t(ep);
        }
        w.seek(std::uint64_t(ep), what + " end");
    }
    if (!found)
        return; // reported by the caller with the list of grids
    // The grid: compression flags, then its metadata (then transform and tree, which OpenVDB
    // reads from a stream that throws at the end of the grid's bytes).
    w.seek(gridPos, "grid '" + gridName + "'");
    w.skip(4, "grid '" + gridName + "' compression");
    w.metaMap("grid '" + gridName + "'");
    if (w.pos() > endPos)
        Walker::fail("grid '" + gridName + "': its metadata runs past the grid's end");
}

std::string describe(const std::exception& e) {
    if (dynamic_cast<const std::ios_base::failure*>(&e))
        return "unexpected end of the data (truncated or corrupt)";
    return e.what();
}

/// Plausibility checks of a grid read from a file (what a corrupt file could get past the
/// reader and what would make the meshers produce garbage or run out of memory).
void checkGrid(const openvdb::FloatGrid& grid, const std::string& path, const std::string& name) {
    const std::string where = "grid '" + name + "': ";
    const openvdb::math::Transform& xform = grid.transform();
    const openvdb::Vec3d voxel = xform.voxelSize();
    for (int a = 0; a < 3; ++a) {
        if (!std::isfinite(voxel[a]) || !(voxel[a] > 0.0))
            throw FrameReadError(path, where + "voxel size " + std::to_string(voxel[a]) +
                                           " is not a positive finite number (corrupt?)");
    }
    const openvdb::FloatTree& tree = grid.tree();
    // Active tiles are meshed voxel by voxel: a corrupt tile flag (a root tile covers 4096^3
    // voxels) would ask for terabytes.
    const openvdb::Index64 tileVoxels = tree.activeTileCount() ? tree.activeVoxelCount() -
                                                                     tree.activeLeafVoxelCount()
                                                               : 0;
    if (tileVoxels > kMaxActiveTileVoxels) {
        throw FrameReadError(path, where + "active tiles cover " + std::to_string(tileVoxels) +
                                       " voxels, more than the " +
                                       std::to_string(kMaxActiveTileVoxels) +
                                       " that can be meshed (corrupt?)");
    }
    // Non-finite values would give non-finite vertices.
    const auto notFinite = [&](const openvdb::Coord& c, float v) {
        std::ostringstream at;
        at << c;
        return FrameReadError(path, where + "value at " + at.str() + " is " + std::to_string(v) +
                                        " (corrupt?)");
    };
    if (!std::isfinite(tree.background()))
        throw FrameReadError(path, where + "background value is not finite (corrupt?)");
    for (auto leaf = tree.cbeginLeaf(); leaf; ++leaf) {
        const float* data = leaf->buffer().data();
        for (openvdb::Index n = 0; n < openvdb::FloatTree::LeafNodeType::SIZE; ++n) {
            if (!std::isfinite(data[n]))
                throw notFinite(leaf->offsetToGlobalCoord(n), data[n]);
        }
    }
    auto tile = tree.cbeginValueAll();
    tile.setMaxDepth(openvdb::FloatTree::RootNodeType::LEVEL - 1); // tiles, not leaf voxels
    for (; tile; ++tile) {
        if (!std::isfinite(*tile))
            throw notFinite(tile.getCoord(), *tile);
    }
    const openvdb::CoordBBox box = grid.evalActiveVoxelBoundingBox();
    for (const openvdb::Coord& c : {box.min(), box.max()}) {
        const openvdb::Vec3d p = xform.indexToWorld(c);
        if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
            throw FrameReadError(path, where + "the transform maps voxels to non-finite "
                                               "positions (corrupt?)");
    }
}

} // namespace

openvdb::FloatGrid::Ptr readFloatGrid(const std::string& path, const std::string& gridName) {
    initializeOnce();
    std::error_code ec;
    if (!std::filesystem::exists(path, ec))
        throw FrameReadError(path, "no such file");
    if (!std::filesystem::is_regular_file(path, ec))
        throw FrameReadError(path, "not a file");
    const std::uint64_t size = std::filesystem::file_size(path, ec);
    if (ec)
        throw FrameReadError(path, "cannot read the file size: " + ec.message());
    std::ifstream is(path, std::ios::in | std::ios::binary);
    if (!is)
        throw FrameReadError(path, std::string("cannot open: ") + std::strerror(errno));
    is.exceptions(std::ios::failbit | std::ios::badbit);

    try {
        walkStructure(is, size, gridName);
    } catch (const Malformed& m) {
        throw FrameReadError(path, "not a readable VDB file: " + m.what);
    } catch (const std::ios_base::failure& e) {
        throw FrameReadError(path, std::string("cannot read the file: ") + e.what());
    }

    FrameArchive archive;
    FrameArchive::Found found;
    try {
        is.seekg(0);
        found = archive.open(is, gridName);
    } catch (const std::bad_alloc&) {
        throw FrameReadError(path, "not a readable VDB file: out of memory reading its header "
                                   "(a corrupt size?)");
    } catch (const std::exception& e) {
        throw FrameReadError(path, "not a readable VDB file: " + describe(e));
    }
    if (!found.found) {
        throw FrameReadError(path, "grid '" + gridName + "': not in the file (grids: " +
                                       (found.names.empty() ? "none" : found.names) + ")");
    }
    if (!openvdb::GridBase::isRegistered(found.descriptor.gridType())) {
        throw FrameReadError(path, "grid '" + gridName + "': unknown grid type '" +
                                       Walker::printable(found.descriptor.gridType()) + "'");
    }

    // Only a float grid is read (not, say, a large points grid renamed by corruption).
    const openvdb::GridBase::Ptr base = openvdb::GridBase::createGrid(found.descriptor.gridType());
    openvdb::FloatGrid::Ptr grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
    if (!grid) {
        throw FrameReadError(path, "grid '" + gridName + "': has type " + base->valueType() +
                                       ", expected float");
    }
    try {
        archive.read(is, found.descriptor, base);
    } catch (const std::bad_alloc&) {
        throw FrameReadError(path, "grid '" + gridName +
                                       "': out of memory while reading (a corrupt size?)");
    } catch (const std::exception& e) {
        throw FrameReadError(path, "grid '" + gridName + "': truncated or corrupt: " + describe(e));
    }
    if (std::uint64_t(is.tellg()) > std::uint64_t(found.descriptor.getEndPos())) {
        throw FrameReadError(path, "grid '" + gridName +
                                       "': truncated or corrupt: read past the grid's end");
    }
    checkGrid(*grid, path, gridName);
    if (grid->tree().activeVoxelCount() == 0) {
        // A frame of sph_sim with no particles in it (before a source starts, after the last
        // has drained) is empty by right: it says so in its metadata, and meshes to nothing.
        const auto count = grid->getMetadata<openvdb::Int64Metadata>("particleCount");
        if (!count || count->value() != 0) {
            throw FrameReadError(path, "grid '" + gridName + "': empty (no active voxels)");
        }
    }
    return grid;
}

} // namespace sph::surfacing
