/// @file Collision.cc
/// Leaf by leaf: a leaf (8^3 voxels) whose centre is farther from the surface than the band
/// plus its own half diagonal holds no band voxel and is skipped (one banded distance query);
/// the others are filled voxel by voxel, in parallel, and attached serially in order.

#include "volume/Collision.h"

#include "volume/Errors.h"

#include <openvdb/tools/SignedFloodFill.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>

namespace sph::volume {
namespace {

using openvdb::Coord;
using FloatLeaf = openvdb::FloatTree::LeafNodeType;

/// The least of the solids' banded distances at @a p.
float unionDistance(const std::vector<geometry::SolidPtr>& solids, const Vec3& p, float band) {
    float d = band;
    for (const geometry::SolidPtr& s : solids)
        d = std::min(d, s->bandedDistance(p, band));
    return d;
}

} // namespace

openvdb::FloatGrid::Ptr collisionLevelSet(const std::vector<geometry::SolidPtr>& solids,
                                          float voxelSize, float halfWidth) {
    if (!(std::isfinite(voxelSize) && voxelSize > 0) || !(std::isfinite(halfWidth) && halfWidth >= 1)) {
        std::ostringstream msg;
        msg << "collision level set: voxel size " << voxelSize << " and half width " << halfWidth
            << " must be finite, positive and the half width at least 1";
        throw RasterError(msg.str());
    }
    if (solids.empty())
        return nullptr;
    const float band = halfWidth * voxelSize;
    openvdb::FloatGrid::Ptr grid = openvdb::createLevelSet<openvdb::FloatGrid>(voxelSize, halfWidth);
    grid->setName("collision");

    Box all = Box::empty();
    for (const geometry::SolidPtr& s : solids)
        all.add(s->bounds().expanded(band));
    // Leaves whose voxels (centres at ijk * voxelSize) cover the grown bounds.
    Coord lo, hi;
    for (int a = 0; a < 3; ++a) {
        lo[a] = int(std::floor(all.min[a] / voxelSize)) & ~7;
        hi[a] = int(std::ceil(all.max[a] / voxelSize)) & ~7;
    }
    std::vector<Coord> origins;
    for (int k = lo[2]; k <= hi[2]; k += 8)
        for (int j = lo[1]; j <= hi[1]; j += 8)
            for (int i = lo[0]; i <= hi[0]; i += 8)
                origins.emplace_back(i, j, k);

    const float halfDiagonal = 3.5f * std::sqrt(3.0f) * voxelSize;
    std::vector<std::unique_ptr<FloatLeaf>> leaves(origins.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, origins.size(), 8),
                      [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t l = r.begin(); l != r.end(); ++l) {
            const Coord o = origins[l];
            const Vec3 centre = voxelSize * Vec3(o[0] + 3.5f, o[1] + 3.5f, o[2] + 3.5f);
            const float reach = band + halfDiagonal;
            if (std::abs(unionDistance(solids, centre, reach + voxelSize)) >= reach)
                continue;
            auto leaf = std::make_unique<FloatLeaf>(o, band, false);
            bool any = false;
            for (openvdb::Index n = 0; n < FloatLeaf::SIZE; ++n) {
                const Coord c = leaf->offsetToGlobalCoord(n);
                const float d = unionDistance(solids, voxelSize * Vec3(c[0], c[1], c[2]), band);
                if (std::abs(d) < band) {
                    leaf->setValueOn(n, d);
                    any = true;
                } else {
                    leaf->setValueOff(n, d < 0 ? -band : band);
                }
            }
            if (any)
                leaves[l] = std::move(leaf);
        }
    });
    auto& tree = grid->tree();
    for (auto& leaf : leaves)
        if (leaf)
            tree.addLeaf(leaf.release());
    // Tiles and skipped leaves inside a solid take the inside value.
    openvdb::tools::signedFloodFill(tree);
    return grid;
}

} // namespace sph::volume
