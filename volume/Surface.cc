/// @file Surface.cc
/// levelSetRebuild meshes the iso surface (volumeToMesh) and measures distances to it
/// (meshToVolume). Both classify "inside" as below the iso value, as in a level set, so the
/// fog volume is first turned into phi = iso - density (background iso), surface phi = 0.

#include "volume/Surface.h"

#include "volume/Rasterize.h"

#include <openvdb/tools/LevelSetRebuild.h>

#include <cmath>
#include <sstream>

namespace sph::volume {

void validateSurface(float isoValue, float halfWidth) {
    if (!std::isfinite(isoValue) || !(isoValue > 0.0f) || !std::isfinite(halfWidth) ||
        !(halfWidth >= 1.0f)) {
        std::ostringstream msg;
        msg << "surface: isoValue " << isoValue << " must be > 0 and halfWidth " << halfWidth
            << " >= 1";
        throw RasterError(msg.str());
    }
}

openvdb::FloatGrid::Ptr surfaceFromDensity(const openvdb::FloatGrid& density, float isoValue,
                                           float halfWidth) {
    initializeOpenVdb();
    validateSurface(isoValue, halfWidth);
    openvdb::FloatGrid::Ptr phi = density.deepCopy();
    // Every inactive value (leaf voxels and tiles) equals the old background 0: now iso.
    phi->tree().root().setBackground(isoValue, /*updateChildNodes=*/true);
    for (auto leaf = phi->tree().beginLeaf(); leaf; ++leaf) {
        for (auto it = leaf->beginValueOn(); it; ++it)
            it.setValue(isoValue - *it);
    }
    openvdb::FloatGrid::Ptr surface = openvdb::tools::levelSetRebuild(*phi, 0.0f, halfWidth);
    surface->setName("surface");
    surface->setGridClass(openvdb::GRID_LEVEL_SET);
    surface->setTransform(density.transform().copy());
    return surface;
}

} // namespace sph::volume
