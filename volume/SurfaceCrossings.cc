/// @file SurfaceCrossings.cc
/// The `surface` level set by distances to the iso crossings (SurfaceMethod::Crossings).
///
/// 1. Every voxel edge the iso surface crosses (an inside voxel, density > iso, beside an
///    outside one) gives a sample: the crossing point p by linear interpolation along the edge
///    and the outward normal n = -grad(density) / |grad(density)| there (central differences
///    at both ends of the edge, interpolated like p). Every point of the iso surface has a
///    sample within a cell's diagonal (sqrt 3 voxels), on an edge of the cell it lies in.
/// 2. Every voxel within reach of a sample takes the sample nearest to it (Euclidean; the
///    first in a fixed order on ties) and the distance to that sample's tangent plane,
///    |n . (x - p)|, with the sign of its own density against the iso value. On a smooth
///    surface this is the distance to the surface up to the curvature times the square of the
///    sample's offset along it (at most about half a voxel): second order, where fast
///    sweeping's is first order. Where the voxel lies off the sample along the surface by
///    more than the samples' spacing allows on a smooth surface (t^2 > 1/2 voxel^2, t the
///    part of x - p across n), it is beyond a convex edge or corner, whose nearest point is
///    the sample itself: the distance is then sqrt(|x - p|^2 - 1/2), which meets the plane's
///    distance where t^2 = 1/2.
///
/// Each leaf of the result is written by one task from the samples of the leaves around it,
/// visited in a fixed order, so the values do not depend on the thread count.

#include "volume/SurfaceCrossings.h"

#include "volume/Errors.h"
#include "volume/LeafKey.h"

#include <openvdb/tools/ChangeBackground.h>
#include <openvdb/tools/Prune.h>
#include <openvdb/tools/SignedFloodFill.h>
#include <openvdb/tree/LeafManager.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace sph::volume {

// Named, not anonymous: sph_volume is one translation unit (VolumeUnit.cc).
namespace crossings {

using openvdb::Coord;
using MaskLeaf = openvdb::MaskTree::LeafNodeType;
using FloatLeaf = openvdb::FloatTree::LeafNodeType;
constexpr int kDim = int(FloatLeaf::DIM);

/// A row of a leaf (8 voxels along z) as one vector (GCC and Clang vector extensions: AVX or
/// SSE as the target has them).
typedef float V8f __attribute__((vector_size(32), aligned(32)));
typedef std::int32_t V8i __attribute__((vector_size(32), aligned(32)));
static_assert(FloatLeaf::DIM == 8, "a leaf row is one V8f");
const V8f kLanes = {0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f, 7.0f};
inline V8f select(V8i mask, V8f yes, V8f no) {
    return reinterpret_cast<V8f>((reinterpret_cast<V8i>(yes) & mask) |
                                 (reinterpret_cast<V8i>(no) & ~mask));
}

struct Sample {
    float p[3]; ///< crossing point, index space relative to its bin's origin
    float n[3]; ///< unit outward normal
};

/// The samples of the crossed edges found from one leaf of the density's topology, their
/// points relative to the leaf's origin (so that they keep their precision far from the
/// grid's origin).
struct LeafSamples {
    Coord origin;
    std::vector<Sample> samples;
    float lo[3] = {0.0f, 0.0f, 0.0f}, hi[3] = {0.0f, 0.0f, 0.0f}; ///< the samples' bounds
};

/// Central-difference gradient of the density at voxel c.
std::array<float, 3> gradient(const openvdb::FloatGrid::ConstAccessor& acc, const Coord& c) {
    std::array<float, 3> g;
    for (int a = 0; a < 3; ++a) {
        Coord lo = c, hi = c;
        lo[a] -= 1;
        hi[a] += 1;
        g[std::size_t(a)] = 0.5f * (acc.getValue(hi) - acc.getValue(lo));
    }
    return g;
}

/// Where along the edge from an inside value ri (> iso) to an outside one ro the iso value
/// is crossed, in [0, 1]; NaN counts as outside (the crossing then at the far end), and
/// infinite values as infinitely far in or out.
float crossingAt(float ri, float ro, float iso) {
    float t;
    if (std::isfinite(ri) && std::isfinite(ro))
        t = (ri - iso) / (ri - ro);
    else if (std::isnan(ro))
        t = 1.0f;
    else if (std::isinf(ri) && std::isinf(ro))
        t = 0.5f;
    else
        t = std::isinf(ri) ? 1.0f : 0.0f;
    return std::isfinite(t) ? std::clamp(t, 0.0f, 1.0f) : 1.0f;
}

/// The sample of the edge from inside voxel ci (value ri) to its neighbour ci + step e_a
/// (value ro), its point relative to @a origin; gi is the density's gradient at ci.
Sample edgeSample(const openvdb::FloatGrid::ConstAccessor& acc, const Coord& ci, float ri,
                  const std::array<float, 3>& gi, float ro, int a, int step, float iso,
                  const Coord& origin) {
    const float t = crossingAt(ri, ro, iso);
    Coord co = ci;
    co[a] += step;
    const std::array<float, 3> go = gradient(acc, co);
    Sample s;
    float len2 = 0.0f;
    for (int k = 0; k < 3; ++k) {
        s.p[k] = float(ci[k] - origin[k]) + (k == a ? float(step) * t : 0.0f);
        s.n[k] = -((1.0f - t) * gi[std::size_t(k)] + t * go[std::size_t(k)]);
        len2 += s.n[k] * s.n[k];
    }
    // The normal must point out of the edge's inside end; where the gradient does not (or
    // is not finite), the edge's own direction is used.
    if (!(len2 > 0.0f) || !std::isfinite(len2) || !(s.n[a] * float(step) > 0.0f)) {
        for (int k = 0; k < 3; ++k)
            s.n[k] = k == a ? float(step) : 0.0f;
    } else {
        const float inv = 1.0f / std::sqrt(len2);
        for (float& v : s.n)
            v *= inv;
    }
    return s;
}

/// The samples of the crossed edges at the active voxels of @a leaf: from an inside voxel
/// to any outside neighbour, and from an outside voxel to an inactive inside neighbour
/// (which no active voxel would find: a background or tile above the iso value).
void collectSamples(const openvdb::FloatGrid& density, float iso, const MaskLeaf& leaf,
                    LeafSamples& out) {
    const openvdb::FloatGrid::ConstAccessor acc = density.getConstAccessor();
    const Coord origin = leaf.origin();
    out.origin = origin;
    // Values inside the leaf straight from the density's leaf (none where the mask's leaf
    // came from an active tile); the six neighbours across its faces through the accessor.
    const FloatLeaf* dl = density.tree().probeConstLeaf(origin);
    const int stride[3] = {kDim * kDim, kDim, 1};
    for (auto it = leaf.cbeginValueOn(); it; ++it) {
        const Coord c = it.getCoord();
        const openvdb::Index offset = it.pos();
        const float rc = dl ? dl->getValue(offset) : acc.getValue(c);
        const bool inside = rc > iso;
        const int local[3] = {int(offset >> (2 * FloatLeaf::LOG2DIM)),
                              int((offset >> FloatLeaf::LOG2DIM) & (kDim - 1)),
                              int(offset & (kDim - 1))};
        bool haveGradient = false;
        std::array<float, 3> gc{};
        for (int a = 0; a < 3; ++a)
            for (int step : {-1, 1}) {
                Coord nb = c;
                nb[a] += step;
                const int l = local[a] + step;
                const bool inLeaf = dl && l >= 0 && l < kDim;
                const openvdb::Index at = openvdb::Index(int(offset) + step * stride[a]);
                if (inside) {
                    const float rn = inLeaf ? dl->getValue(at) : acc.getValue(nb);
                    if (rn > iso)
                        continue;
                    if (!haveGradient) {
                        gc = gradient(acc, c);
                        haveGradient = true;
                    }
                    out.samples.push_back(edgeSample(acc, c, rc, gc, rn, a, step, iso, origin));
                } else {
                    // Only an inactive inside neighbour: an active one finds the edge itself.
                    if (inLeaf ? dl->isValueOn(at) : acc.isValueOn(nb))
                        continue;
                    const float rn = inLeaf ? dl->getValue(at) : acc.getValue(nb);
                    if (rn > iso)
                        out.samples.push_back(
                            edgeSample(acc, nb, rn, gradient(acc, nb), rc, a, -step, iso, origin));
                }
            }
    }
    for (int k = 0; k < 3; ++k) {
        out.lo[k] = std::numeric_limits<float>::max();
        out.hi[k] = -std::numeric_limits<float>::max();
        for (const Sample& s : out.samples) {
            out.lo[k] = std::min(out.lo[k], s.p[k]);
            out.hi[k] = std::max(out.hi[k], s.p[k]);
        }
    }
}

/// Writes the distances of one leaf of the result from the samples of the bins around it.
struct Distances {
    const openvdb::FloatGrid* density;
    float iso;
    const std::vector<LeafSamples>* bins;
    const std::vector<std::pair<std::uint64_t, std::uint32_t>>* index; ///< key -> bin, sorted
    int reachLeaves; ///< leaves per axis around a leaf whose samples can reach it
    float reach;     ///< index units: samples farther than this are not looked at
    float voxel;     ///< m
    float band;      ///< m, the result's half width
    float offset;    ///< m, subtracted from the distance

    const LeafSamples* find(const Coord& origin) const {
        const std::uint64_t key = leafKey(origin);
        auto it =
            std::lower_bound(index->begin(), index->end(), std::make_pair(key, std::uint32_t(0)));
        if (it == index->end() || it->first != key)
            return nullptr;
        return &(*bins)[it->second];
    }

    void operator()(FloatLeaf& leaf, std::size_t) const {
        std::array<float, FloatLeaf::SIZE> best2, plane;
        best2.fill(std::numeric_limits<float>::infinity());
        plane.fill(0.0f);
        const Coord o = leaf.origin();
        const float r2 = reach * reach;
        for (int bx = -reachLeaves; bx <= reachLeaves; ++bx)
            for (int by = -reachLeaves; by <= reachLeaves; ++by)
                for (int bz = -reachLeaves; bz <= reachLeaves; ++bz) {
                    const LeafSamples* bin = find(o.offsetBy(bx * kDim, by * kDim, bz * kDim));
                    // The bin's local coordinates in this leaf's: its origin's offset.
                    const float shift[3] = {float(bx * kDim), float(by * kDim), float(bz * kDim)};
                    if (!bin || !near(*bin, shift))
                        continue;
                    for (const Sample& s : bin->samples)
                        splat(s, shift, r2, best2, plane);
                }
        // The sign from the density's leaf at the same origin, or from its tile there.
        const FloatLeaf* dl = density->tree().probeConstLeaf(o);
        const float tile = dl ? 0.0f : density->tree().getValue(o);
        for (openvdb::Index i = 0; i < FloatLeaf::SIZE; ++i) {
            const bool inside = (dl ? dl->getValue(i) : tile) > iso;
            float v;
            if (best2[i] <= r2) {
                // The plane's distance, unless the voxel lies off the sample along the
                // surface by more than the samples' half diagonal (a voxel face's, 1/2 in
                // square): beyond a convex edge or corner the sample itself is the nearest
                // point, and its distance takes over.
                const float magnitude =
                    std::sqrt(std::max(plane[i] * plane[i], best2[i] - 0.5f)) * voxel;
                v = (inside ? -magnitude : magnitude) - offset;
            } else {
                v = inside ? -std::numeric_limits<float>::max() : std::numeric_limits<float>::max();
            }
            if (std::abs(v) < band)
                leaf.setValueOn(i, v);
            else
                leaf.setValueOff(i, v < 0.0f ? -band : band);
        }
    }

    /// Whether some sample of @a bin, its origin at @a shift in this leaf's coordinates, may
    /// be within the reach of the leaf.
    bool near(const LeafSamples& bin, const float* shift) const {
        for (int k = 0; k < 3; ++k)
            if (bin.hi[k] + shift[k] + reach < 0.0f ||
                bin.lo[k] + shift[k] - reach > float(kDim - 1))
                return false;
        return true;
    }

    /// Offers sample s (of a bin whose origin is at @a shift in the leaf's coordinates) to the
    /// voxels of the leaf within the reach of it.
    static void splat(const Sample& s, const float* shift, float r2,
                      std::array<float, FloatLeaf::SIZE>& best2,
                      std::array<float, FloatLeaf::SIZE>& plane) {
        const float lx = s.p[0] + shift[0], ly = s.p[1] + shift[1], lz = s.p[2] + shift[2];
        const float r = std::sqrt(r2);
        auto range = [&](float u, int& lo, int& hi) {
            lo = std::max(0, int(std::ceil(u - r)));
            hi = std::min(kDim - 1, int(std::floor(u + r)));
            return lo <= hi;
        };
        int x0, x1, y0, y1, z0, z1;
        if (!range(lx, x0, x1) || !range(ly, y0, y1) || !range(lz, z0, z1))
            return; // z0, z1: whether the reach meets the leaf; its rows are masked
        for (int x = x0; x <= x1; ++x) {
            const float dx = float(x) - lx;
            for (int y = y0; y <= y1; ++y) {
                const float dy = float(y) - ly;
                const float dxy2 = dx * dx + dy * dy;
                if (dxy2 > r2)
                    continue;
                const float pxy = s.n[0] * dx + s.n[1] * dy;
                const std::size_t row =
                    std::size_t((x << (2 * FloatLeaf::LOG2DIM)) + (y << FloatLeaf::LOG2DIM));
                // The whole row of 8 voxels at once, the reach as a mask.
                V8f b, q;
                std::memcpy(&b, best2.data() + row, sizeof b);
                std::memcpy(&q, plane.data() + row, sizeof q);
                const V8f dz = kLanes - lz;
                const V8f e2 = dxy2 + dz * dz;
                const V8i take = (e2 <= r2) & (e2 < b);
                b = select(take, e2, b);
                q = select(take, pxy + s.n[2] * dz, q);
                std::memcpy(best2.data() + row, &b, sizeof b);
                std::memcpy(plane.data() + row, &q, sizeof q);
            }
        }
    }
};

} // namespace crossings

openvdb::FloatGrid::Ptr crossingsSurface(const openvdb::FloatGrid& density, float isoValue,
                                         float sweepWidth, float halfWidth, float offset) {
    using namespace crossings;
    const float voxel = static_cast<float>(density.voxelSize()[0]);
    const float band = halfWidth * voxel;

    openvdb::MaskGrid mask(false);
    mask.tree().topologyUnion(density.tree());
    mask.tree().voxelizeActiveTiles(); // a surface through an active tile is found too
    std::vector<const MaskLeaf*> leaves;
    leaves.reserve(mask.tree().leafCount());
    for (auto it = mask.tree().cbeginLeaf(); it; ++it)
        leaves.push_back(&*it);
    std::vector<LeafSamples> bins(leaves.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, leaves.size(), 16),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                          for (std::size_t i = r.begin(); i < r.end(); ++i)
                              collectSamples(density, isoValue, *leaves[i], bins[i]);
                      });

    // The reach in leaves (below), and the leaf keys' range: every leaf looked up lies
    // within reachLeaves + 1 leaves of a bin.
    const float reach = std::sqrt(sweepWidth * sweepWidth + 3.0f);
    const int reachLeaves = int(std::ceil(reach / float(kDim)));
    std::vector<std::pair<std::uint64_t, std::uint32_t>> index;
    for (std::size_t i = 0; i < bins.size(); ++i) {
        if (bins[i].samples.empty())
            continue;
        for (int k = 0; k < 3; ++k)
            if (std::abs(std::int64_t(bins[i].origin[k] / kDim)) >=
                kKeyBias - std::int64_t(reachLeaves) - 2)
                throw RasterError("surface: the density has voxels more than " +
                                  std::to_string((kKeyBias - reachLeaves - 2) * kDim) +
                                  " voxels from the origin along an axis");
        index.emplace_back(leafKey(bins[i].origin), std::uint32_t(i));
    }
    if (index.empty()) // no surface: nothing, or fluid below the iso value
        return openvdb::createLevelSet<openvdb::FloatGrid>(voxel, halfWidth);
    std::sort(index.begin(), index.end());

    // The reach (above): a voxel within sweepWidth w of the surface has a sample within
    // sqrt(w^2 + 3) voxels: the surface point nearest to it lies in a cell of 8 voxel
    // centres that the surface divides, so on an edge of that cell, at most the cell's
    // diagonal (sqrt 3) from the point, there is a sample.

    auto result = openvdb::FloatGrid::create(band);
    {
        openvdb::FloatGrid::Accessor acc = result->getAccessor();
        for (const auto& [key, bin] : index) {
            const Coord o = bins[bin].origin;
            // The leaves that the bin's samples reach (their bounds grown by the reach).
            int from[3], to[3];
            for (int k = 0; k < 3; ++k) {
                from[k] = int(std::floor((bins[bin].lo[k] - reach) / float(kDim)));
                to[k] = int(std::floor((bins[bin].hi[k] + reach) / float(kDim)));
            }
            for (int bx = from[0]; bx <= to[0]; ++bx)
                for (int by = from[1]; by <= to[1]; ++by)
                    for (int bz = from[2]; bz <= to[2]; ++bz)
                        acc.touchLeaf(o.offsetBy(bx * kDim, by * kDim, bz * kDim));
        }
    }
    openvdb::tree::LeafManager<openvdb::FloatTree>(result->tree())
        .foreach (
            Distances{&density, isoValue, &bins, &index, reachLeaves, reach, voxel, band, offset});
    // The tiles between the leaves take their sign from the leaves around them; the leaves
    // keep theirs (minLevel 1): every voxel of a leaf has the sign of its own density
    // already, where filling a leaf from its active values would follow the scan order.
    openvdb::tools::signedFloodFill(result->tree(), /*threaded=*/true, /*grainSize=*/1,
                                    /*minLevel=*/1);
    openvdb::tools::pruneLevelSet(result->tree());
    return result;
}

} // namespace sph::volume
