#include "VdbIO.h"

#include "Errors.h"

#include <volume/VdbStructure.h>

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
        volume::checkVdbStructure(is, size, gridName);
    } catch (const volume::VdbStructureError& m) {
        throw FrameReadError(path, std::string("not a readable VDB file: ") + m.what());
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
                                       volume::printableName(found.descriptor.gridType()) + "'");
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
