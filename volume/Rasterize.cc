/// @file Rasterize.cc
/// Leaf-major rasterisation. Particles are sorted by the 8^3-voxel block (leaf node) holding
/// their nearest voxel; every candidate leaf then gathers, in a fixed order, the particles of
/// the blocks around it into local 512-voxel buffers, so each voxel's sum is accumulated in
/// the same order whatever the thread count (bit-identical results), and only leaves with a
/// non-zero voxel are allocated and attached to the tree, serially, in sorted order.

#include "volume/Rasterize.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <mutex>
#include <sstream>
#include <utility>
#include <vector>

namespace sph::volume {

void initializeOpenVdb() {
    static std::once_flag once;
    std::call_once(once, [] { openvdb::initialize(); });
}

void validate(const RasterSettings& s) {
    auto check = [](const char* name, float value) {
        if (!std::isfinite(value) || value <= 0.0f) {
            std::ostringstream msg;
            msg << "raster settings: " << name << " = " << value
                << " is not a finite positive number";
            throw RasterError(msg.str());
        }
    };
    check("voxelSize", s.voxelSize);
    check("supportRadius", s.supportRadius);
    check("particleMass", s.particleMass);
    check("restDensity", s.restDensity);
    if (!(s.pruneBelow >= 0.0f && s.pruneBelow < 1.0f)) {
        std::ostringstream msg;
        msg << "raster settings: pruneBelow = " << s.pruneBelow << " is not in [0, 1)";
        throw RasterError(msg.str());
    }
    if (double(s.supportRadius) / double(s.voxelSize) > 4096.0) {
        std::ostringstream msg;
        msg << "raster settings: supportRadius " << s.supportRadius << " spans more than 4096"
            << " voxels of size " << s.voxelSize;
        throw RasterError(msg.str());
    }
}

namespace {

using openvdb::Coord;
using FloatLeaf = openvdb::FloatTree::LeafNodeType;
using Vec3fLeaf = openvdb::Vec3fTree::LeafNodeType;

constexpr int kLeafLog2 = 3;
constexpr int kLeafDim = 1 << kLeafLog2;
constexpr int kLeafSize = kLeafDim * kLeafDim * kLeafDim;
/// Block coordinates are packed 21 bits an axis, biased to be non-negative.
constexpr int kKeyBits = 21;
constexpr std::int64_t kKeyBias = std::int64_t(1) << (kKeyBits - 1);
constexpr std::uint64_t kKeyMask = (std::uint64_t(1) << kKeyBits) - 1;
/// Positions must lie within this many voxels of the origin (keeps block keys in range).
constexpr double kMaxVoxelCoord = double(1 << 22);
/// Four floats: half a leaf row along z (GCC/Clang vector extension, one SSE register).
typedef float Quad __attribute__((vector_size(16)));
typedef std::int32_t QuadMask __attribute__((vector_size(16)));

Quad loadQuad(const float* p) {
    Quad r;
    std::memcpy(&r, p, sizeof(Quad));
    return r;
}

void storeQuad(float* p, const Quad& r) {
    std::memcpy(p, &r, sizeof(Quad));
}

/// Below this many elements sorts run serially.
constexpr std::size_t kParallelSortMin = 1 << 14;

std::uint64_t packKey(std::int64_t bx, std::int64_t by, std::int64_t bz) {
    return (std::uint64_t(bx + kKeyBias) << (2 * kKeyBits)) |
           (std::uint64_t(by + kKeyBias) << kKeyBits) | std::uint64_t(bz + kKeyBias);
}

Coord leafOrigin(std::uint64_t key) {
    const auto axis = [key](int shift) {
        return int(std::int64_t((key >> shift) & kKeyMask) - kKeyBias) * kLeafDim;
    };
    return Coord(axis(2 * kKeyBits), axis(kKeyBits), axis(0));
}

template <typename T> void sortVector(std::vector<T>& v) {
    if (v.size() >= kParallelSortMin)
        tbb::parallel_sort(v.begin(), v.end());
    else
        std::sort(v.begin(), v.end());
}

/// The lowest particle index failing `bad`, or count if none (deterministic error reports).
template <typename Pred> std::size_t firstBad(std::size_t count, const Pred& bad) {
    return tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, count, 4096), count,
        [&](const tbb::blocked_range<std::size_t>& r, std::size_t found) {
            for (std::size_t i = r.begin(); i < r.end() && i < found; ++i) {
                if (bad(i))
                    return i;
            }
            return found;
        },
        [](std::size_t a, std::size_t b) { return std::min(a, b); });
}

void validate(const ParticleView& view, bool withVelocity) {
    if (view.count == 0)
        return;
    if (view.count > std::size_t(std::numeric_limits<std::uint32_t>::max())) {
        throw RasterError("particles: more than 2^32 - 1 particles");
    }
    if (!view.positions)
        throw RasterError("particles: positions is null");
    auto fail = [](std::size_t i, const char* what) {
        std::ostringstream msg;
        msg << "particle " << i << ": " << what;
        throw RasterError(msg.str());
    };
    const float* p = view.positions;
    std::size_t i = firstBad(view.count, [p](std::size_t k) {
        return !std::isfinite(p[3 * k]) || !std::isfinite(p[3 * k + 1]) ||
               !std::isfinite(p[3 * k + 2]);
    });
    if (i < view.count)
        fail(i, "position is not finite");
    if (withVelocity && view.velocities) {
        const float* v = view.velocities;
        i = firstBad(view.count, [v](std::size_t k) {
            return !std::isfinite(v[3 * k]) || !std::isfinite(v[3 * k + 1]) ||
                   !std::isfinite(v[3 * k + 2]);
        });
        if (i < view.count)
            fail(i, "velocity is not finite");
    }
    if (withVelocity && view.velocities && view.densities) {
        const float* d = view.densities;
        i = firstBad(view.count,
                     [d](std::size_t k) { return !std::isfinite(d[k]) || !(d[k] > 0.0f); });
        if (i < view.count)
            fail(i, "density is not a finite positive number");
    }
}

/// Particles sorted by (block key, index), with their data gathered in that order.
struct Bins {
    std::vector<std::uint64_t> keys;  ///< sorted unique block keys
    std::vector<std::uint32_t> start; ///< keys.size() + 1 offsets into the sorted arrays
    std::vector<float> pos;           ///< 3 per sorted particle
    std::vector<float> vel;           ///< 3 per sorted particle (velocity only)
    std::vector<float> invRho;        ///< 1 / rho_j per sorted particle (velocity only)
};

Bins binParticles(const ParticleView& view, const RasterSettings& s, bool withVelocity) {
    const std::size_t n = view.count;
    const double invVoxel = 1.0 / double(s.voxelSize);
    std::vector<std::pair<std::uint64_t, std::uint32_t>> order(n);
    const std::size_t tooFar = firstBad(n, [&](std::size_t i) {
        std::int64_t b[3];
        for (int a = 0; a < 3; ++a) {
            const double t = double(view.positions[3 * i + a]) * invVoxel;
            if (!(std::abs(t) < kMaxVoxelCoord))
                return true;
            // Arithmetic shift floors negative voxel indices to their block.
            b[a] = std::int64_t(std::floor(t + 0.5)) >> kLeafLog2;
        }
        order[i] = {packKey(b[0], b[1], b[2]), std::uint32_t(i)};
        return false;
    });
    if (tooFar < n) {
        std::ostringstream msg;
        msg << "particle " << tooFar << ": position lies more than " << kMaxVoxelCoord
            << " voxels of size " << s.voxelSize << " from the origin";
        throw RasterError(msg.str());
    }
    sortVector(order);

    Bins bins;
    for (std::size_t i = 0; i < n; ++i) {
        if (i == 0 || order[i].first != order[i - 1].first) {
            bins.keys.push_back(order[i].first);
            bins.start.push_back(std::uint32_t(i));
        }
    }
    bins.start.push_back(std::uint32_t(n));

    bins.pos.resize(3 * n);
    if (withVelocity) {
        bins.vel.resize(3 * n);
        bins.invRho.resize(n);
    }
    const float invRho0 = 1.0f / s.restDensity;
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, n, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
            for (std::size_t k = r.begin(); k < r.end(); ++k) {
                const std::size_t i = order[k].second;
                for (int a = 0; a < 3; ++a)
                    bins.pos[3 * k + a] = view.positions[3 * i + a];
                if (withVelocity) {
                    for (int a = 0; a < 3; ++a)
                        bins.vel[3 * k + a] = view.velocities[3 * i + a];
                    bins.invRho[k] = view.densities ? 1.0f / view.densities[i] : invRho0;
                }
            }
        });
    return bins;
}

/// Every block within `reach` blocks (per axis) of an occupied block: sorted, unique.
std::vector<std::uint64_t> candidateLeaves(const std::vector<std::uint64_t>& occupied, int reach) {
    std::vector<std::uint64_t> keys = occupied;
    for (int axis = 0; axis < 3; ++axis) {
        const std::uint64_t step = std::uint64_t(1) << (axis * kKeyBits);
        std::vector<std::uint64_t> grown;
        grown.reserve(keys.size() * std::size_t(2 * reach + 1));
        for (std::uint64_t k : keys) {
            for (int d = -reach; d <= reach; ++d) {
                grown.push_back(k + std::uint64_t(std::int64_t(d)) * step);
            }
        }
        sortVector(grown);
        grown.erase(std::unique(grown.begin(), grown.end()), grown.end());
        keys.swap(grown);
    }
    return keys;
}

/// Accumulates, into one leaf's buffers, the contributions of all binned particles within
/// `reach` blocks, in key order then sorted-particle order.
class LeafRasterizer {
public:
    LeafRasterizer(const Bins& bins, const RasterSettings& s, int reach, bool withVelocity)
        : mBins(bins), mReach(reach), mVelocity(withVelocity), mPrune(s.pruneBelow),
          mVoxel(s.voxelSize),
          mInvH(1.0f / s.supportRadius),
          // W_poly6 = 315 / (64 pi h^3) (1 - r^2/h^2)^3, times m / rho0.
          mScale(
              float(315.0 /
                    (64.0 * openvdb::math::pi<double>() * std::pow(double(s.supportRadius), 3.0)) *
                    double(s.particleMass) / double(s.restDensity))) {}

    /// Fills the buffers for the leaf at `origin`; returns false if no voxel was touched.
    bool run(const Coord& origin) {
        std::fill(mDensity.begin(), mDensity.end(), 0.0f);
        if (mVelocity) {
            std::fill(mWeight.begin(), mWeight.end(), 0.0f);
            for (auto& c : mMomentum)
                std::fill(c.begin(), c.end(), 0.0f);
        }
        // Voxel centres of this leaf along each axis, in units of h.
        std::array<std::array<float, kLeafDim>, 3> centre;
        for (int a = 0; a < 3; ++a) {
            for (int i = 0; i < kLeafDim; ++i) {
                centre[a][i] = float(origin[a] + i) * mVoxel * mInvH;
            }
        }
        const std::int64_t bx = origin.x() >> kLeafLog2, by = origin.y() >> kLeafLog2,
                           bz = origin.z() >> kLeafLog2;
        bool touched = false;
        for (std::int64_t x = bx - mReach; x <= bx + mReach; ++x) {
            for (std::int64_t y = by - mReach; y <= by + mReach; ++y) {
                // Blocks (x, y, bz - reach .. bz + reach) are consecutive keys, and their
                // particles consecutive in the sorted arrays.
                const auto first = std::lower_bound(mBins.keys.begin(), mBins.keys.end(),
                                                    packKey(x, y, bz - mReach));
                const auto last =
                    std::upper_bound(first, mBins.keys.end(), packKey(x, y, bz + mReach));
                if (first == last)
                    continue;
                const std::uint32_t begin = mBins.start[std::size_t(first - mBins.keys.begin())];
                const std::uint32_t end = mBins.start[std::size_t(last - mBins.keys.begin())];
                for (std::uint32_t p = begin; p < end; ++p) {
                    touched |= splat(p, centre);
                }
            }
        }
        return touched;
    }

    FloatLeaf* makeDensityLeaf(const Coord& origin) const {
        auto* leaf = new FloatLeaf(origin, 0.0f, false);
        for (int i = 0; i < kLeafSize; ++i) {
            if (mDensity[i] > mPrune)
                leaf->setValueOn(openvdb::Index(i), mDensity[i]);
        }
        return leaf;
    }

    Vec3fLeaf* makeVelocityLeaf(const Coord& origin) const {
        auto* leaf = new Vec3fLeaf(origin, openvdb::Vec3f(0.0f), false);
        for (int i = 0; i < kLeafSize; ++i) {
            if (!(mDensity[i] > mPrune))
                continue;
            openvdb::Vec3f v(0.0f);
            if (mWeight[i] > 0.0f) {
                v = openvdb::Vec3f(mMomentum[0][i], mMomentum[1][i], mMomentum[2][i]) / mWeight[i];
            }
            leaf->setValueOn(openvdb::Index(i), v);
        }
        return leaf;
    }

private:
    /// Adds particle p (sorted index) to the buffers; true if it reaches any voxel.
    bool splat(std::uint32_t p, const std::array<std::array<float, kLeafDim>, 3>& centre) {
        const float* xp = &mBins.pos[3 * std::size_t(p)];
        float x[3];
        for (int a = 0; a < 3; ++a) {
            x[a] = xp[a] * mInvH;
            // Cheap reject: outside the leaf's box of voxel centres grown by h.
            if (x[a] <= centre[a][0] - 1.0f || x[a] >= centre[a][kLeafDim - 1] + 1.0f) {
                return false;
            }
        }
        // Squared distances per axis in units of h^2: r^2/h^2 = dx2 + dy2 + dz2 separates.
        alignas(32) float d2[3][kLeafDim];
        for (int a = 0; a < 3; ++a) {
            for (int i = 0; i < kLeafDim; ++i) {
                const float d = centre[a][i] - x[a];
                d2[a][i] = d * d;
            }
        }
        // Nearest z voxel of each half row: a half row whose nearest voxel is outside the
        // support would only add zeros, so it is skipped (the sums are unchanged).
        const float nearLow = *std::min_element(d2[2], d2[2] + 4);
        const float nearHigh = *std::min_element(d2[2] + 4, d2[2] + 8);
        bool touched = false;
        for (int i = 0; i < kLeafDim; ++i) {
            if (d2[0][i] >= 1.0f)
                continue;
            for (int j = 0; j < kLeafDim; ++j) {
                const float dxy = d2[0][i] + d2[1][j];
                if (dxy >= 1.0f)
                    continue;
                touched = true;
                const int row = (i << (2 * kLeafLog2)) | (j << kLeafLog2);
                for (int half = 0; half < 2; ++half) {
                    if (dxy + (half ? nearHigh : nearLow) >= 1.0f)
                        continue;
                    const int k = 4 * half;
                    if (!mVelocity) {
                        addDensityQuad(mDensity.data() + row + k, d2[2] + k, dxy, mScale);
                    } else {
                        addVelocityQuad(row + k, d2[2] + k, dxy, &mBins.vel[3 * std::size_t(p)],
                                        mBins.invRho[p]);
                    }
                }
            }
        }
        return touched;
    }

    /// W / (315 / (64 pi h^3)) = (1 - r^2/h^2)^3 for four voxels of a z row. Voxels outside
    /// the support get q = 0 and add exactly +0, which keeps the row branch-free without
    /// changing any sum.
    static Quad kernelQuad(const float* dz2, float dxy) {
        Quad q = 1.0f - (dxy + loadQuad(dz2));
        // Lanes with q <= 0 become +0 (a comparison gives all-ones or zero bits per lane).
        q = Quad(QuadMask(q > 0.0f) & QuadMask(q));
        return q * q * q;
    }

    static void addDensityQuad(float* dens, const float* dz2, float dxy, float scale) {
        storeQuad(dens, loadQuad(dens) + scale * kernelQuad(dz2, dxy));
    }

    void addVelocityQuad(int offset, const float* dz2, float dxy, const float* v, float invRho) {
        const Quad w = kernelQuad(dz2, dxy);
        float* dens = mDensity.data() + offset;
        storeQuad(dens, loadQuad(dens) + mScale * w);
        const Quad wr = w * invRho;
        float* wsum = mWeight.data() + offset;
        storeQuad(wsum, loadQuad(wsum) + wr);
        for (int a = 0; a < 3; ++a) {
            float* m = mMomentum[a].data() + offset;
            storeQuad(m, loadQuad(m) + wr * v[a]);
        }
    }

    const Bins& mBins;
    const int mReach;
    const bool mVelocity;
    const float mPrune;
    const float mVoxel, mInvH, mScale;
    alignas(64) std::array<float, kLeafSize> mDensity{};
    alignas(64) std::array<float, kLeafSize> mWeight{};
    alignas(64) std::array<std::array<float, kLeafSize>, 3> mMomentum{};
};

RasterGrids rasterizeImpl(const ParticleView& view, const RasterSettings& s, bool withVelocity) {
    initializeOpenVdb();
    validate(s);
    withVelocity = withVelocity && view.velocities != nullptr;
    validate(view, withVelocity);

    const auto transform = openvdb::math::Transform::createLinearTransform(s.voxelSize);
    RasterGrids grids;
    grids.density = openvdb::FloatGrid::create(0.0f);
    grids.density->setName("density");
    grids.density->setGridClass(openvdb::GRID_FOG_VOLUME);
    grids.density->setTransform(transform);
    if (withVelocity) {
        grids.vel = openvdb::Vec3fGrid::create(openvdb::Vec3f(0.0f));
        grids.vel->setName("vel");
        grids.vel->setGridClass(openvdb::GRID_UNKNOWN);
        grids.vel->setVectorType(openvdb::VEC_CONTRAVARIANT_RELATIVE);
        grids.vel->setTransform(transform);
    }
    if (view.count == 0)
        return grids;

    const Bins bins = binParticles(view, s, withVelocity);
    // A particle's nearest voxel v is within 1/2 voxel of it, so it reaches voxels with
    // |i - v| < h / voxel + 1/2, hence blocks within ceil(extent / 8) of v's block.
    const int extent = int(std::ceil(double(s.supportRadius) / double(s.voxelSize) + 0.5));
    const int reach = (extent + kLeafDim - 1) / kLeafDim;
    const std::vector<std::uint64_t> leaves = candidateLeaves(bins.keys, reach);

    std::vector<std::unique_ptr<FloatLeaf>> densityLeaves(leaves.size());
    std::vector<std::unique_ptr<Vec3fLeaf>> velLeaves(withVelocity ? leaves.size() : 0);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, leaves.size(), 16),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                          // Heap-allocated: the buffers are 10 KB.
                          auto raster =
                              std::make_unique<LeafRasterizer>(bins, s, reach, withVelocity);
                          for (std::size_t l = r.begin(); l < r.end(); ++l) {
                              const Coord origin = leafOrigin(leaves[l]);
                              if (!raster->run(origin))
                                  continue;
                              std::unique_ptr<FloatLeaf> leaf(raster->makeDensityLeaf(origin));
                              if (leaf->isEmpty())
                                  continue; // touched only through underflow to zero
                              densityLeaves[l] = std::move(leaf);
                              if (withVelocity)
                                  velLeaves[l].reset(raster->makeVelocityLeaf(origin));
                          }
                      });

    // Serial, in sorted order: the tree takes ownership of the leaves.
    auto& densityTree = grids.density->tree();
    for (auto& leaf : densityLeaves) {
        if (leaf)
            densityTree.addLeaf(leaf.release());
    }
    if (withVelocity) {
        auto& velTree = grids.vel->tree();
        for (auto& leaf : velLeaves) {
            if (leaf)
                velTree.addLeaf(leaf.release());
        }
    }
    return grids;
}

} // namespace

RasterGrids rasterize(const ParticleView& view, const RasterSettings& settings) {
    return rasterizeImpl(view, settings, true);
}

openvdb::FloatGrid::Ptr rasterizeDensity(const ParticleView& view, const RasterSettings& settings) {
    return rasterizeImpl(view, settings, false).density;
}

} // namespace sph::volume
