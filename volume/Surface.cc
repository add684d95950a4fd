/// @file Surface.cc
/// Fast sweeping (fogToSdf) takes the fog volume as it is (inside = above the iso value) and
/// gives distances on a band of voxels around the iso crossings, then cut to the narrow band.
/// levelSetRebuild meshes the iso surface (volumeToMesh) and measures distances to it
/// (meshToVolume); both classify "inside" as below the iso value, as in a level set, so the
/// fog volume is first turned into phi = iso - density (background iso), surface phi = 0.
/// The default method, distances to the iso crossings, is SurfaceCrossings.cc.

#include "volume/Surface.h"

#include "volume/Rasterize.h"
#include "volume/SurfaceCrossings.h"

#include <openvdb/tools/ChangeBackground.h>
#include <openvdb/tools/FastSweeping.h>
#include <openvdb/tools/LevelSetRebuild.h>
#include <openvdb/tools/Morphology.h>
#include <openvdb/tools/Prune.h>
#include <openvdb/tools/SignedFloodFill.h>
#include <openvdb/tree/LeafManager.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace sph::volume {

void validateSurface(float isoValue, float halfWidth, float offset) {
    if (!std::isfinite(isoValue) || !(isoValue > 0.0f) || !std::isfinite(halfWidth) ||
        !(halfWidth >= 1.0f) || !std::isfinite(offset)) {
        std::ostringstream msg;
        msg << "surface: isoValue " << isoValue << " must be > 0, halfWidth " << halfWidth
            << " >= 1 and offset " << offset << " finite";
        throw RasterError(msg.str());
    }
}

namespace {

openvdb::FloatGrid::Ptr rebuild(const openvdb::FloatGrid& density, float isoValue,
                                float halfWidth) {
    openvdb::FloatGrid::Ptr phi = density.deepCopy();
    // Every inactive value (leaf voxels and tiles) equals the old background 0: now iso.
    phi->tree().root().setBackground(isoValue, /*updateChildNodes=*/true);
    for (auto leaf = phi->tree().beginLeaf(); leaf; ++leaf) {
        for (auto it = leaf->beginValueOn(); it; ++it)
            it.setValue(isoValue - *it);
    }
    return openvdb::tools::levelSetRebuild(*phi, 0.0f, halfWidth);
}

/// Marks the voxels of `mask` (the density's topology) whose density is on the other side
/// of the iso value than one of their six face neighbours: the voxels the surface passes
/// between. Each leaf writes only its own voxels; density is read through one accessor a leaf.
struct MarkCrossings {
    const openvdb::FloatGrid* density;
    float iso;
    void operator()(openvdb::MaskTree::LeafNodeType& leaf, std::size_t) const {
        openvdb::FloatGrid::ConstAccessor acc = density->getConstAccessor();
        for (openvdb::Index i = 0; i < openvdb::MaskTree::LeafNodeType::SIZE; ++i) {
            if (!leaf.isValueOn(i))
                continue;
            const openvdb::Coord c = leaf.offsetToGlobalCoord(i);
            const bool in = acc.getValue(c) > iso;
            bool crossing = false;
            for (int axis = 0; axis < 3 && !crossing; ++axis)
                for (int step : {-1, 1}) {
                    openvdb::Coord n = c;
                    n[axis] += step;
                    if ((acc.getValue(n) > iso) != in) {
                        crossing = true;
                        break;
                    }
                }
            if (!crossing)
                leaf.setValueOff(i);
        }
    }
};

/// Moves the field's zero out by `offset` (phi - offset) and cuts it to the band
/// |phi| < band: active values beyond it become inactive +-band, and so do the inactive
/// voxels, which fogToSdf left at +-FLT_MAX with the sign of their density against the iso
/// value (NaN counts as outside).
struct CutToBand {
    float band;
    float offset = 0.0f;
    void operator()(openvdb::FloatTree::LeafNodeType& leaf, std::size_t) const {
        for (openvdb::Index i = 0; i < openvdb::FloatTree::LeafNodeType::SIZE; ++i) {
            const float v = leaf.getValue(i) - offset;
            if (leaf.isValueOn(i) && std::abs(v) < band)
                leaf.setValueOnly(i, v);
            else
                leaf.setValueOff(i, v < 0.0f ? -band : band);
        }
    }
};

/// Limits a leaf of the sweep's domain to the dilated mask: its active voxels become those of
/// the mask's leaf at the same origin (none where the mask has no leaf); values are kept.
struct LimitToMask {
    const openvdb::MaskTree* mask;
    void operator()(openvdb::FloatTree::LeafNodeType& leaf, std::size_t) const {
        const openvdb::MaskTree::LeafNodeType* m = mask->probeConstLeaf(leaf.origin());
        leaf.setValueMask(m ? m->valueMask() : openvdb::FloatTree::LeafNodeType::NodeMaskType());
    }
};

/// CutToBand{band, offset} over @a sdf's leaves, then the level set's background, the signs
/// of the tiles between the leaves (inside or out) and pruning.
void cutToBand(openvdb::FloatGrid& sdf, float band, float offset) {
    openvdb::tree::LeafManager<openvdb::FloatTree>(sdf.tree()).foreach (CutToBand{band, offset});
    openvdb::tools::changeLevelSetBackground(sdf.tree(), band);
    openvdb::tools::signedFloodFill(sdf.tree());
    openvdb::tools::pruneLevelSet(sdf.tree());
}

/// Fast sweeping on a narrow domain: the voxels within ceil(sweepWidth) + 1 (in each axis) of
/// a crossing; then moved out by @a offset and cut to @a halfWidth. The sweep and the cut
/// visit only the band's leaves; marking the crossings and copying the density still visit
/// every density voxel.
openvdb::FloatGrid::Ptr sweep(const openvdb::FloatGrid& density, float isoValue, float sweepWidth,
                              float halfWidth, float offset) {
    using openvdb::FloatTree;
    using openvdb::MaskTree;
    const float band = halfWidth * static_cast<float>(density.voxelSize()[0]);
    openvdb::MaskGrid mask(false);
    mask.tree().topologyUnion(density.tree());
    mask.tree().voxelizeActiveTiles(); // a surface through an active tile is found too
    openvdb::tree::LeafManager<MaskTree>(mask.tree()).foreach (MarkCrossings{&density, isoValue});
    if (mask.tree().activeVoxelCount() == 0) // no surface: nothing, or fluid below the iso value
        return openvdb::createLevelSet<openvdb::FloatGrid>(density.voxelSize()[0], halfWidth);
    openvdb::tools::dilateActiveValues(mask.tree(), static_cast<int>(std::ceil(sweepWidth)) + 1,
                                       openvdb::tools::NN_FACE_EDGE_VERTEX,
                                       openvdb::tools::IGNORE_TILES);
    // The domain: the density's leaves (all of them, so the interior keeps its densities: the
    // sweep's stencils read the inactive neighbours of the band), extended to where the band
    // reaches past the density's support (density 0 there), active only on the mask.
    openvdb::FloatGrid::Ptr domain = density.deepCopy();
    domain->tree().voxelizeActiveTiles();
    domain->tree().topologyUnion(mask.tree());
    openvdb::tree::LeafManager<FloatTree>(domain->tree()).foreach (LimitToMask{&mask.tree()});
    openvdb::FloatGrid::Ptr sdf = openvdb::tools::fogToSdf(*domain, isoValue, /*nIter=*/1);
    cutToBand(*sdf, band, offset);
    return sdf;
}

} // namespace

openvdb::FloatGrid::Ptr surfaceFromDensity(const openvdb::FloatGrid& density, float isoValue,
                                           float halfWidth, SurfaceMethod method, float offset) {
    initializeOpenVdb();
    validateSurface(isoValue, halfWidth, offset);
    const float voxel = static_cast<float>(density.voxelSize()[0]);
    // Distances on a band wider by the offset: every voxel within halfWidth of the moved
    // surface is within halfWidth + |offset| of the iso surface, so its distance is known.
    const float wider = offset == 0.0f ? halfWidth : halfWidth + std::abs(offset) / voxel;
    openvdb::FloatGrid::Ptr surface;
    if (method == SurfaceMethod::FastSweeping) {
        surface = sweep(density, isoValue, wider, halfWidth, offset);
    } else if (method == SurfaceMethod::Crossings) {
        surface = crossingsSurface(density, isoValue, wider, halfWidth, offset);
    } else {
        surface = rebuild(density, isoValue, wider);
        if (offset != 0.0f)
            cutToBand(*surface, halfWidth * voxel, offset);
    }
    surface->setName("surface");
    surface->setGridClass(openvdb::GRID_LEVEL_SET);
    surface->setTransform(density.transform().copy());
    return surface;
}

namespace {

/// The radical inverse of @a i in @a base (Halton's sequence): deterministic (no <random>
/// distribution, whose results differ between standard libraries) and evenly spread for few
/// samples. The rotations built from it go through std::sin and std::cos, so another libm may
/// round them differently.
double radicalInverse(unsigned i, unsigned base) {
    double result = 0.0, scale = 1.0 / base;
    for (; i > 0; i /= base, scale /= base)
        result += scale * double(i % base);
    return result;
}

/// Rotation @a sample of kSurfaceShiftOrientations: Shoemake's uniform rotation (1992) of
/// three Halton coordinates.
Eigen::Matrix3d orientation(unsigned sample) {
    const double u1 = radicalInverse(sample, 2), u2 = radicalInverse(sample, 3),
                 u3 = radicalInverse(sample, 5), twoPi = 2.0 * 3.14159265358979323846;
    const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
    return Eigen::Quaterniond(b * std::cos(twoPi * u3), a * std::sin(twoPi * u2),
                              a * std::cos(twoPi * u2), b * std::sin(twoPi * u3))
        .toRotationMatrix();
}

constexpr unsigned kSurfaceShiftOrientations = 16;
constexpr double kSurfaceShiftPatch = 4.0; ///< the measured patch's side, spacings

} // namespace

float flatSurfaceShift(const RasterSettings& settings, float isoValue) {
    if (settings.kernel == SurfaceKernel::Isotropic)
        return 0.0f;
    const double d = settings.particleSpacing, h = settings.supportRadius;
    if (!(d > 0.0) || !(h > 0.0) || !std::isfinite(d) || !std::isfinite(h) || h > 100.0 * d)
        throw RasterError("surface shift: particleSpacing and supportRadius must be > 0 (and "
                          "h at most 100 d)");
    // How far the patch's grid values depend on the lattice: a kernel reaches h from its
    // centre, and a centre depends on the neighbourhood (radius R) of its particle (with the
    // inflating step, on its neighbours' neighbourhoods too). In a uniform half-space a
    // centre moves by about a spacing, not R, so R + h + 2 d is enough: measured at the
    // defaults, with inflation -0.5 too, the shift is the same to 1e-5 d with 3 R + h
    // (shareReach() bounds the general case more loosely). The lattice extends that far
    // beyond the patch, sideways and downwards.
    const double reach = double(settings.anisotropy.radiusFactor) * h + h + 2.0 * d;
    const double patch = kSurfaceShiftPatch * d, halfWidth = 0.5 * patch + reach + d,
                 depth = reach + 2.0 * d;
    const int extent =
        int(std::ceil(std::sqrt(2.0 * halfWidth * halfWidth + depth * depth) / d)) + 1;
    RasterSettings s = settings;
    s.pruneBelow = 0.0f;
    s.shareAxis = -1;
    s.shareFrom = -std::numeric_limits<double>::infinity();
    s.shareTo = std::numeric_limits<double>::infinity();
    std::vector<float> positions;
    // The mean iso crossing over the voxel columns whose centres lie in the patch, the top
    // at y = 0.
    auto crossing = [&](const ParticleView& view, SurfaceKernel kernel) {
        s.kernel = kernel;
        const openvdb::FloatGrid::Ptr grid = rasterizeDensity(view, s);
        const openvdb::FloatGrid::ConstAccessor acc = grid->getConstAccessor();
        const openvdb::math::Transform& xf = grid->transform();
        const openvdb::Coord lo = xf.worldToIndexCellCentered(
                                 openvdb::Vec3d(-0.5 * patch, -depth, -0.5 * patch)),
                             hi = xf.worldToIndexCellCentered(
                                 openvdb::Vec3d(0.5 * patch, h + d, 0.5 * patch));
        // At least the column nearest the middle, whatever the voxel size.
        const int xEnd = std::max(hi.x(), lo.x() + 1), zEnd = std::max(hi.z(), lo.z() + 1);
        double sum = 0.0;
        int columns = 0;
        for (int x = lo.x(); x < xEnd; ++x)
            for (int z = lo.z(); z < zEnd; ++z) {
                // Down from above the kernel's reach to the first voxel inside.
                for (int y = hi.y() + 1; y > lo.y(); --y) {
                    const float a = acc.getValue(openvdb::Coord(x, y - 1, z)),
                                b = acc.getValue(openvdb::Coord(x, y, z));
                    if (a > isoValue && b <= isoValue) {
                        const double t = (double(a) - isoValue) / (double(a) - double(b));
                        sum += xf.indexToWorld(openvdb::Vec3d(x, y - 1 + t, z)).y();
                        ++columns;
                        break;
                    }
                }
            }
        if (columns == 0)
            throw RasterError("surface shift: the lattice half-space has no iso crossing at " +
                              std::to_string(isoValue));
        return sum / columns;
    };
    double total = 0.0;
    for (unsigned sample = 1; sample <= kSurfaceShiftOrientations; ++sample) {
        // The lattice turned by a rotation of the sample and moved by a fraction of a cell,
        // cut by the plane y = 0.
        const Eigen::Matrix3d r = orientation(sample);
        const Eigen::Vector3d o(radicalInverse(sample, 7), radicalInverse(sample, 11),
                                radicalInverse(sample, 13));
        positions.clear();
        for (int i = -extent; i <= extent; ++i)
            for (int j = -extent; j <= extent; ++j)
                for (int k = -extent; k <= extent; ++k) {
                    const Eigen::Vector3d p = r * ((Eigen::Vector3d(i, j, k) + o) * d);
                    if (p.y() > 0.0 || p.y() < -depth || std::abs(p.x()) > halfWidth ||
                        std::abs(p.z()) > halfWidth)
                        continue;
                    for (int a = 0; a < 3; ++a)
                        positions.push_back(static_cast<float>(p[a]));
                }
        ParticleView view;
        view.count = positions.size() / 3;
        view.positions = positions.data();
        total += crossing(view, SurfaceKernel::Isotropic) - crossing(view, settings.kernel);
    }
    return static_cast<float>(total / kSurfaceShiftOrientations);
}

} // namespace sph::volume
