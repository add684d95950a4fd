/// @file Points.cc

#include "volume/Points.h"

#include "volume/Rasterize.h"
#include "volume/VdbStructure.h"

#include <openvdb/points/PointConversion.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <cstdint>
#include <filesystem>
#include <fstream>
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

ParticleView PointsFile::view() const {
    ParticleView v;
    v.count = ids.size();
    v.positions = positions.data();
    v.velocities = velocities.empty() ? nullptr : velocities.data();
    v.ids = ids.data();
    return v;
}

PointsFile readPointsFile(const std::string& path) {
    namespace pts = openvdb::points;
    initializeOpenVdb();
    auto fail = [&path](const std::string& what) { throw IoError(path + ": " + what); };
    // The structure first: OpenVDB trusts the counts and lengths in it.
    {
        std::error_code ec;
        const std::uintmax_t size = std::filesystem::file_size(path, ec);
        if (ec)
            fail("cannot read the file: " + ec.message());
        std::ifstream is(path, std::ios::in | std::ios::binary);
        if (!is)
            fail("cannot open the file");
        is.exceptions(std::ios::failbit | std::ios::badbit);
        try {
            checkVdbStructure(is, size, "points");
        } catch (const VdbStructureError& e) {
            fail(std::string("not a readable VDB file: ") + e.what());
        } catch (const std::ios_base::failure& e) {
            fail(std::string("cannot read the file: ") + e.what());
        }
    }
    pts::PointDataGrid::Ptr grid;
    double time = 0.0, fps = 0.0;
    float supportRadius = 0.0f, spacing = 0.0f;
    try {
        openvdb::io::File file(path);
        file.open(false);
        if (!file.hasGrid("points"))
            fail("no grid named points (not a points file of sph_sim)");
        grid = openvdb::gridPtrCast<pts::PointDataGrid>(file.readGrid("points"));
        const openvdb::MetaMap::Ptr meta = file.getMetadata();
        if (meta) {
            if (auto t = meta->getMetadata<openvdb::DoubleMetadata>("time"))
                time = t->value();
            if (auto f = meta->getMetadata<openvdb::DoubleMetadata>("fps"))
                fps = f->value();
            if (auto h = meta->getMetadata<openvdb::FloatMetadata>("supportRadius"))
                supportRadius = h->value();
            if (auto d = meta->getMetadata<openvdb::FloatMetadata>("particleSpacing"))
                spacing = d->value();
        }
        file.close();
    } catch (const IoError&) {
        throw;
    } catch (const std::exception& e) { // openvdb::Exception, or a corrupt size's bad_alloc
        fail(std::string("cannot read the points: ") + e.what());
    }
    if (!grid)
        fail("the grid named points is not a PointDataGrid");
    std::vector<openvdb::Vec3f> x, v;
    std::vector<std::int32_t> id;
    bool hasV = false, hasId = false, first = true;
    try {
        // A corrupt count (or uniform arrays) could make a small file expand to billions of
        // points; no encoding of positions sph_sim or a DCC tool writes takes under a byte a
        // point.
        openvdb::Index64 total = 0;
        for (auto leaf = grid->tree().cbeginLeaf(); leaf; ++leaf)
            total += leaf->pointCount();
        std::error_code ec;
        const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
        if (!ec && total > bytes)
            fail("the file claims " + std::to_string(total) + " points in " +
                 std::to_string(bytes) + " bytes (corrupt: a point takes a byte at least)");
        for (auto leaf = grid->tree().cbeginLeaf(); leaf; ++leaf) {
            const auto& set = leaf->attributeSet();
            const std::size_t pIndex = set.find("P");
            if (pIndex == openvdb::points::AttributeSet::INVALID_POS)
                fail("the points have no position attribute P");
            const std::size_t vIndex = set.find("v"), idIndex = set.find("id");
            const bool leafV = vIndex != openvdb::points::AttributeSet::INVALID_POS;
            const bool leafId = idIndex != openvdb::points::AttributeSet::INVALID_POS;
            if (!first && (leafV != hasV || leafId != hasId))
                fail("the leaves do not all have the same attributes (v, id)");
            hasV = leafV;
            hasId = leafId;
            first = false;
            // The offsets must not decrease, and every array must hold the leaf's points.
            openvdb::Index32 previous = 0;
            for (openvdb::Index i = 0; i < pts::PointDataGrid::TreeType::LeafNodeType::SIZE; ++i) {
                const openvdb::Index32 end = leaf->getValue(i);
                if (end < previous)
                    fail("a leaf's point offsets decrease");
                previous = end;
            }
            const openvdb::Index64 count = leaf->pointCount();
            pts::AttributeHandle<openvdb::Vec3f> pHandle(leaf->constAttributeArray(pIndex));
            std::unique_ptr<pts::AttributeHandle<openvdb::Vec3f>> vHandle;
            std::unique_ptr<pts::AttributeHandle<std::int32_t>> idHandle;
            if (hasV)
                vHandle = std::make_unique<pts::AttributeHandle<openvdb::Vec3f>>(
                    leaf->constAttributeArray(vIndex));
            if (hasId)
                idHandle = std::make_unique<pts::AttributeHandle<std::int32_t>>(
                    leaf->constAttributeArray(idIndex));
            auto holds = [count](const auto& h) { return h.isUniform() || h.size() >= count; };
            if (!holds(pHandle) || (vHandle && !holds(*vHandle)) || (idHandle && !holds(*idHandle)))
                fail("a leaf's attribute arrays are shorter than its points");
            for (auto it = leaf->beginIndexOn(); it; ++it) {
                const openvdb::Vec3d world =
                    grid->transform().indexToWorld(pHandle.get(*it) + it.getCoord().asVec3d());
                x.emplace_back(float(world.x()), float(world.y()), float(world.z()));
                if (hasV)
                    v.push_back(vHandle->get(*it));
                id.push_back(hasId ? idHandle->get(*it) : std::int32_t(id.size()));
            }
        }
    } catch (const IoError&) {
        throw;
    } catch (const std::exception& e) { // a wrong attribute type, a corrupt size
        fail(std::string("cannot read the points: ") + e.what());
    }
    std::vector<std::size_t> order(x.size());
    std::iota(order.begin(), order.end(), std::size_t(0));
    std::stable_sort(order.begin(), order.end(),
                     [&id](std::size_t a, std::size_t b) { return id[a] < id[b]; });
    PointsFile out;
    out.time = time;
    out.fps = fps;
    out.supportRadius = supportRadius;
    out.particleSpacing = spacing;
    for (std::size_t k : order) {
        for (int a = 0; a < 3; ++a) {
            if (!std::isfinite(x[k][a])) {
                std::ostringstream msg;
                msg << "particle id " << id[k] << ": position is not finite";
                fail(msg.str());
            }
            out.positions.push_back(x[k][a]);
            if (hasV)
                out.velocities.push_back(v[k][a]);
        }
        out.ids.push_back(std::uint32_t(id[k]));
    }
    return out;
}

} // namespace sph::volume
