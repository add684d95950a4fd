#include "AnalyticGrids.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace sph::surfacing::analytic {

openvdb::FloatGrid::Ptr makeFogGrid(const SignedDistance& distance, const openvdb::BBoxd& worldBox,
                                    const FogSettings& settings) {
    const double h = settings.voxelSize;
    const double ramp = settings.rampHalfWidth * h;
    const double band = settings.bandHalfWidth * h;
    const openvdb::Coord lo(int(std::floor(worldBox.min().x() / h)) - 1,
                            int(std::floor(worldBox.min().y() / h)) - 1,
                            int(std::floor(worldBox.min().z() / h)) - 1);
    const openvdb::Coord hi(int(std::ceil(worldBox.max().x() / h)) + 1,
                            int(std::ceil(worldBox.max().y() / h)) + 1,
                            int(std::ceil(worldBox.max().z() / h)) + 1);

    // One partial grid per x slab of leaf thickness; slabs are disjoint, so merging them in
    // order gives the same tree whatever the thread count.
    const int slabLo = lo.x() >> 3, slabHi = hi.x() >> 3;
    std::vector<openvdb::FloatGrid::Ptr> slabs(std::size_t(slabHi - slabLo + 1));
    tbb::parallel_for(0, int(slabs.size()), [&](int s) {
        auto grid = openvdb::FloatGrid::create(0.0f);
        auto acc = grid->getAccessor();
        const int x0 = std::max(lo.x(), (slabLo + s) * 8), x1 = std::min(hi.x(), x0 | 7);
        for (int i = x0; i <= x1; ++i) {
            for (int j = lo.y(); j <= hi.y(); ++j) {
                for (int k = lo.z(); k <= hi.z(); ++k) {
                    const double d = distance(openvdb::Vec3d(i * h, j * h, k * h));
                    const double value = std::clamp(0.5 - d / (2.0 * ramp), 0.0, 1.0);
                    if (value <= 0.0)
                        continue;
                    if (band > 0.0 && std::abs(d) >= band)
                        continue;
                    acc.setValue(openvdb::Coord(i, j, k), float(value));
                }
            }
        }
        slabs[std::size_t(s)] = grid;
    });
    auto grid = openvdb::FloatGrid::create(0.0f);
    for (auto& slab : slabs)
        grid->tree().merge(slab->tree());
    grid->setTransform(openvdb::math::Transform::createLinearTransform(h));
    grid->setGridClass(openvdb::GRID_FOG_VOLUME);
    grid->setName("density");
    return grid;
}

openvdb::FloatGrid::Ptr makeFogSphere(const openvdb::Vec3d& centre, double radius,
                                      const FogSettings& settings) {
    const double pad = (settings.rampHalfWidth + 2.0) * settings.voxelSize;
    const openvdb::BBoxd box(centre - openvdb::Vec3d(radius + pad),
                             centre + openvdb::Vec3d(radius + pad));
    return makeFogGrid([=](const openvdb::Vec3d& p) { return (p - centre).length() - radius; }, box,
                       settings);
}

openvdb::FloatGrid::Ptr makeFogTorus(const openvdb::Vec3d& centre, double majorRadius,
                                     double minorRadius, const FogSettings& settings) {
    const double pad = (settings.rampHalfWidth + 2.0) * settings.voxelSize;
    const double r = majorRadius + minorRadius + pad;
    const openvdb::BBoxd box(centre - openvdb::Vec3d(r, r, minorRadius + pad),
                             centre + openvdb::Vec3d(r, r, minorRadius + pad));
    return makeFogGrid(
        [=](const openvdb::Vec3d& p) {
            const openvdb::Vec3d q = p - centre;
            const double ring = std::sqrt(q.x() * q.x() + q.y() * q.y()) - majorRadius;
            return std::sqrt(ring * ring + q.z() * q.z()) - minorRadius;
        },
        box, settings);
}

openvdb::FloatGrid::Ptr makeFogTwoSpheres(const openvdb::Vec3d& centre, double radius,
                                          const FogSettings& settings) {
    const double pad = (settings.rampHalfWidth + 2.0) * settings.voxelSize;
    const openvdb::Vec3d c1 = centre - openvdb::Vec3d(radius, 0, 0);
    const openvdb::Vec3d c2 = centre + openvdb::Vec3d(radius, 0, 0);
    const openvdb::BBoxd box(centre - openvdb::Vec3d(2 * radius + pad, radius + pad, radius + pad),
                             centre + openvdb::Vec3d(2 * radius + pad, radius + pad, radius + pad));
    return makeFogGrid(
        [=](const openvdb::Vec3d& p) {
            return std::min((p - c1).length() - radius, (p - c2).length() - radius);
        },
        box, settings);
}

} // namespace sph::surfacing::analytic
