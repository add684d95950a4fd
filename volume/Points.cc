/// @file Points.cc

#include "volume/Points.h"

#include "volume/Rasterize.h"

#include <openvdb/points/PointConversion.h>

#include <cmath>
#include <cstdint>
#include <sstream>
#include <vector>

namespace sph::volume {

openvdb::points::PointDataGrid::Ptr pointsFromParticles(const ParticleView& view, float cellSize) {
    namespace pts = openvdb::points;
    initializeOpenVdb();
    if (!std::isfinite(cellSize) || !(cellSize > 0.0f)) {
        std::ostringstream msg;
        msg << "points: cell size " << cellSize << " is not a finite positive number";
        throw RasterError(msg.str());
    }
    if (view.count > 0 && !view.positions)
        throw RasterError("particles: positions is null");
    const std::size_t n = view.count;
    std::vector<openvdb::Vec3f> positions(n);
    for (std::size_t i = 0; i < n; ++i) {
        const float* p = view.positions + 3 * i;
        if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) {
            std::ostringstream msg;
            msg << "particle " << i << ": position is not finite";
            throw RasterError(msg.str());
        }
        positions[i] = openvdb::Vec3f(p[0], p[1], p[2]);
    }
    const auto transform = openvdb::math::Transform::createLinearTransform(cellSize);
    const pts::PointAttributeVector<openvdb::Vec3f> positionList(positions);
    const auto index = openvdb::tools::createPointIndexGrid<openvdb::tools::PointIndexGrid>(
        positionList, *transform);
    auto grid = pts::createPointDataGrid<pts::NullCodec, pts::PointDataGrid>(*index, positionList,
                                                                             *transform);
    grid->setName("points");
    auto& tree = grid->tree();
    if (n == 0 || !tree.cbeginLeaf())
        return grid;

    if (view.velocities) {
        std::vector<openvdb::Vec3f> v(n);
        for (std::size_t i = 0; i < n; ++i) {
            const float* q = view.velocities + 3 * i;
            v[i] = openvdb::Vec3f(q[0], q[1], q[2]);
        }
        pts::appendAttribute<openvdb::Vec3f>(tree, "v");
        pts::populateAttribute(tree, index->tree(), "v",
                               pts::PointAttributeVector<openvdb::Vec3f>(v));
    }
    if (view.densities) {
        std::vector<float> rho(view.densities, view.densities + n);
        pts::appendAttribute<float>(tree, "density");
        pts::populateAttribute(tree, index->tree(), "density",
                               pts::PointAttributeVector<float>(rho));
    }
    std::vector<std::int32_t> ids(n);
    for (std::size_t i = 0; i < n; ++i) {
        ids[i] = view.ids ? std::int32_t(view.ids[i]) : std::int32_t(i);
    }
    pts::appendAttribute<std::int32_t>(tree, "id");
    pts::populateAttribute(tree, index->tree(), "id", pts::PointAttributeVector<std::int32_t>(ids));
    return grid;
}

} // namespace sph::volume
