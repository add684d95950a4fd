#include "VdbIO.h"

#include "Errors.h"

#include <exception>
#include <filesystem>
#include <mutex>

namespace sph::surfacing {

namespace {

void initializeOnce() {
    static std::once_flag flag;
    std::call_once(flag, [] { openvdb::initialize(); });
}

std::string gridNames(openvdb::io::File& file) {
    std::string names;
    for (auto it = file.beginName(); it != file.endName(); ++it) {
        names += (names.empty() ? "" : ", ") + it.gridName();
    }
    return names.empty() ? "none" : names;
}

} // namespace

openvdb::FloatGrid::Ptr readFloatGrid(const std::string& path, const std::string& gridName) {
    initializeOnce();
    std::error_code ec;
    if (!std::filesystem::exists(path, ec))
        throw FrameReadError(path, "no such file");
    if (!std::filesystem::is_regular_file(path, ec))
        throw FrameReadError(path, "not a file");

    openvdb::io::File file(path);
    try {
        // Read everything now (no delayed loading), so truncation shows up here.
        file.open(/*delayLoad=*/false);
    } catch (const std::exception& e) {
        throw FrameReadError(path, std::string("not a readable VDB file: ") + e.what());
    }

    openvdb::GridBase::Ptr base;
    try {
        if (!file.hasGrid(gridName)) {
            const std::string names = gridNames(file);
            file.close();
            throw FrameReadError(path,
                                 "grid '" + gridName + "': not in the file (grids: " + names + ")");
        }
        base = file.readGrid(gridName);
        file.close();
    } catch (const FrameReadError&) {
        throw;
    } catch (const std::exception& e) {
        throw FrameReadError(path, "grid '" + gridName + "': truncated or corrupt: " + e.what());
    }

    openvdb::FloatGrid::Ptr grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
    if (!grid) {
        throw FrameReadError(path, "grid '" + gridName + "': has type " + base->valueType() +
                                       ", expected float");
    }
    if (grid->tree().activeVoxelCount() == 0) {
        throw FrameReadError(path, "grid '" + gridName + "': empty (no active voxels)");
    }
    return grid;
}

} // namespace sph::surfacing
