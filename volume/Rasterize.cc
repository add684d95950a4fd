/// @file Rasterize.cc
/// Leaf-major rasterisation. Particles are sorted by the 8^3-voxel block (leaf node) holding
/// their nearest voxel; every candidate leaf then gathers, in a fixed order, the particles of
/// the blocks within reach of it (one block around it while h <= 8.5 voxels) into local
/// 512-voxel buffers, so each voxel's sum is accumulated in the same order whatever the
/// thread count (bit-identical results), and only leaves with a voxel above the prune
/// threshold are allocated and attached to the tree, serially, in sorted order.
///
/// The kernel works on pairs of z rows (16 floats, one AVX-512 register; the compiler splits
/// the vector types where there is none): per particle and leaf, the per-axis squared
/// distances are computed once, and each row pair within reach costs a subtract, a clamp at
/// zero, a multiply and a fused multiply-add, as (c (1 - r^2/h^2))^3 with c^3 folded in.

#include "volume/Rasterize.h"

#include "geometry/KernelShapes.h"

#include "volume/Anisotropy.h"
#include "volume/LeafKey.h"

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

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
#include <type_traits>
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
    if (s.kernel != SurfaceKernel::Isotropic && s.kernel != SurfaceKernel::Anisotropic)
        throw RasterError("raster settings: kernel is neither isotropic nor anisotropic");
    if (s.densityKernel != DensityKernel::Poly6 && s.densityKernel != DensityKernel::CubicSpline &&
        s.densityKernel != DensityKernel::WendlandC2)
        throw RasterError("raster settings: densityKernel is none of poly6, cubicSpline, "
                          "wendlandC2");
    if (s.kernel == SurfaceKernel::Anisotropic)
        validate(s.anisotropy);
    if (!(s.pruneBelow >= 0.0f && s.pruneBelow < 1.0f)) {
        std::ostringstream msg;
        msg << "raster settings: pruneBelow = " << s.pruneBelow << " is not in [0, 1)";
        throw RasterError(msg.str());
    }
    if (s.shareAxis < -1 || s.shareAxis > 2 || std::isnan(s.shareFrom) ||
        std::isnan(s.shareTo) || s.shareFrom > s.shareTo) {
        std::ostringstream msg;
        msg << "raster settings: the share [" << s.shareFrom << ", " << s.shareTo
            << ") of axis " << s.shareAxis << " does not exist";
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
/// Positions must lie within this many voxels of the origin (keeps LeafKey.h's keys in range).
constexpr double kMaxVoxelCoord = double(1 << 22);
/// Below this many elements sorts run serially.
constexpr std::size_t kParallelSortMin = 1 << 14;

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

// Without AVX-512 GCC notes that returning a 64-byte vector changes the ABI; these functions
// have internal linkage, so no ABI is involved.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

/// Eight and sixteen floats (GCC/Clang vector extensions): one AVX2 / AVX-512 register, or
/// several narrower ones where those are missing (the compiler splits the operations).
typedef float F8 __attribute__((vector_size(32)));
typedef float F16 __attribute__((vector_size(64)));
typedef std::int32_t I16 __attribute__((vector_size(64)));

F16 load16(const float* p) {
    F16 r;
    std::memcpy(&r, p, sizeof(F16));
    return r;
}

void store16(float* p, const F16& v) {
    std::memcpy(p, &v, sizeof(F16));
}

/// Lanes 0..15 hold 0..7, 0..7: the z index of a voxel in a pair of z rows of a leaf.
const F16 kIotaZ = {0, 1, 2, 3, 4, 5, 6, 7, 0, 1, 2, 3, 4, 5, 6, 7};
const F8 kIota8 = {0, 1, 2, 3, 4, 5, 6, 7};

/// A particle as the kernel sees it: its position in voxels relative to its block's origin,
/// and per axis the voxel rows of its block within reach (voxels farther away than
/// KernelConstants::reachVoxels lie outside the support), so a neighbouring block's range is
/// a shift by its offset.
struct Local {
    float pos[3];
    std::int16_t first[3], last[3];
};

/// An anisotropic particle's kernel (Anisotropy.h), in voxel units: the quadratic form
/// q = r^T M r (h^2 / voxel^2 folded in, so the support is q < 1; xx, yy, zz, 2 xy, 2 xz,
/// 2 yz) and the weight scale m W_poly6(0) / (rho0 a1 a2 a3 (1 - 0)^3).
struct Ellipse {
    float m[6];
    float scale;
};

/// Particles sorted by (block key, index), with what the kernel needs gathered in that order.
struct Bins {
    std::vector<std::uint64_t> keys;    ///< sorted unique block keys
    std::vector<std::uint32_t> start;   ///< keys.size() + 1 offsets into the sorted arrays
    std::vector<std::uint64_t> columns; ///< sorted unique (x, y) of the keys (key >> kKeyBits)
    std::vector<std::uint32_t> columnStart; ///< columns.size() + 1 offsets into keys
    std::vector<Local> local; ///< per sorted particle
    std::vector<Ellipse> ellipse; ///< per sorted particle (anisotropic kernels only)
    /// 4 per sorted particle (velocity only): v_j / rho_j, 1 / rho_j.
    std::vector<float> vel;
};

std::uint64_t columnOf(std::uint64_t key) {
    return key >> kKeyBits;
}

std::int64_t blockZ(std::uint64_t key) {
    return std::int64_t(key & kKeyMask);
}

/// @a ellipsoids: the anisotropic kernels, whose centres are view.positions (null: isotropic).
Bins binParticles(const ParticleView& view, const RasterSettings& s, float reachVoxels,
                  bool withVelocity, const Ellipsoids* ellipsoids) {
    const std::size_t n = view.count;
    const double invVoxel = 1.0 / double(s.voxelSize);
    std::vector<std::pair<std::uint64_t, std::uint32_t>> order(n);
    std::vector<float> local(3 * n);
    const std::size_t tooFar = firstBad(n, [&](std::size_t i) {
        std::int64_t b[3];
        for (int a = 0; a < 3; ++a) {
            const double t = double(view.positions[3 * i + a]) * invVoxel;
            if (!(std::abs(t) < kMaxVoxelCoord))
                return true;
            // Arithmetic shift floors negative voxel indices to their block.
            b[a] = std::int64_t(std::floor(t + 0.5)) >> kLeafLog2;
            local[3 * i + a] = float(t - double(b[a] * kLeafDim));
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
            const std::uint64_t key = order[i].first;
            if (bins.keys.empty() || columnOf(key) != columnOf(bins.keys.back())) {
                bins.columns.push_back(columnOf(key));
                bins.columnStart.push_back(std::uint32_t(bins.keys.size()));
            }
            bins.keys.push_back(key);
            bins.start.push_back(std::uint32_t(i));
        }
    }
    bins.start.push_back(std::uint32_t(n));
    bins.columnStart.push_back(std::uint32_t(bins.keys.size()));

    bins.local.resize(n);
    if (ellipsoids)
        bins.ellipse.resize(n);
    const double hVoxels = double(s.supportRadius) / double(s.voxelSize);
    // m W_poly6(0) / rho0, as in KernelConstants.
    const double peak = kernel::kPoly6Norm / std::pow(double(s.supportRadius), 3.0) *
                        double(s.particleMass) / double(s.restDensity);
    if (withVelocity)
        bins.vel.resize(4 * n);
    const float invRho0 = 1.0f / s.restDensity;
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, n, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
            for (std::size_t k = r.begin(); k < r.end(); ++k) {
                const std::size_t i = order[k].second;
                Local& l = bins.local[k];
                for (int a = 0; a < 3; ++a) {
                    const float u = local[3 * i + a];
                    // An ellipsoid reaches its extent along the axis, grown by the same
                    // rounding margin as the isotropic reach.
                    const float reach =
                        ellipsoids ? float(double(ellipsoids->extent[3 * i + a]) * hVoxels *
                                               (1.0 + 1e-5) + 1e-3)
                                   : reachVoxels;
                    l.pos[a] = u;
                    l.first[a] = std::int16_t(std::ceil(u - reach));
                    l.last[a] = std::int16_t(std::floor(u + reach));
                }
                if (ellipsoids) {
                    const float* f = &ellipsoids->form[6 * i];
                    const float* ax = &ellipsoids->axes[3 * i];
                    const double toVoxel = 1.0 / (hVoxels * hVoxels);
                    Ellipse& e = bins.ellipse[k];
                    for (int c = 0; c < 6; ++c)
                        e.m[c] = float(double(f[c]) * toVoxel * (c < 3 ? 1.0 : 2.0));
                    e.scale = float(peak / (double(ax[0]) * double(ax[1]) * double(ax[2])));
                }
                if (withVelocity) {
                    const float invRho = view.densities ? 1.0f / view.densities[i] : invRho0;
                    for (int a = 0; a < 3; ++a)
                        bins.vel[4 * k + a] = view.velocities[3 * i + a] * invRho;
                    bins.vel[4 * k + 3] = invRho;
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

/// The kernel's constants, in voxel units.
struct KernelConstants {
    /// Support radius in voxels, grown by a margin that float rounding cannot cross: rows
    /// farther than this from a particle are skipped; nearer ones outside the support add +0.
    float reachVoxels;
    /// The kernel is evaluated as (c (1 - r^2/h^2))^3 with c^3 = 315 / (64 pi h^3) m / rho0,
    /// i.e. m W_poly6 / rho0, so that a voxel costs one multiply and one fused multiply-add
    /// after the clamp; `cube` is c, `cubeOverH2` is c (voxel / h)^2 (r in voxels).
    /// The other kernels: `cube` is 1 and `cubeOverH2` (voxel / h)^2, so that the same rows
    /// give s = 1 - r^2/h^2 (clamped at 0), and the weight is `scale` K(q), q = sqrt(1 - s),
    /// with `scale` their normalisation / h^3 times m / rho0.
    float cube, cubeOverH2;
    float scale = 1.0f;
    DensityKernel shape;
    float prune;

    explicit KernelConstants(const RasterSettings& s) : shape(s.densityKernel) {
        const double ratio = double(s.supportRadius) / double(s.voxelSize);
        reachVoxels = float(ratio * (1.0 + 1e-5) + 1e-3);
        const double perVolume =
            double(s.particleMass) / double(s.restDensity) / std::pow(double(s.supportRadius), 3.0);
        prune = s.pruneBelow;
        if (shape == DensityKernel::Poly6) {
            // W_poly6 = 315 / (64 pi h^3) (1 - r^2/h^2)^3, times m / rho0.
            const double poly6 = kernel::kPoly6Norm * perVolume;
            cube = float(std::cbrt(poly6));
            cubeOverH2 = float(std::cbrt(poly6) / (ratio * ratio));
            return;
        }
        cube = 1.0f;
        cubeOverH2 = float(1.0 / (ratio * ratio));
        scale = float(
            (shape == DensityKernel::CubicSpline ? kernel::kCubicNorm : kernel::kWendlandNorm) *
            perVolume);
    }

    /// Blocks (per axis) around a particle's block that its support can reach: its nearest
    /// voxel v is within 1/2 voxel of it, so it reaches voxels with |i - v| < reach + 1/2.
    int reachBlocks() const {
        const int voxels = int(std::ceil(double(reachVoxels) + 0.5)) - 1;
        return std::max(1, (voxels + kLeafDim - 1) / kLeafDim);
    }
};

F16 maxZero(F16 q) {
#if defined(__AVX512F__) && defined(__clang__)
    return F16(_mm512_max_ps(__m512(q), _mm512_set1_ps(0.0f)));
#elif defined(__AVX512F__)
    // The intrinsic _mm512_max_ps, spelt out: GCC 12's passes an undefined vector it warns on.
    const __m512 zero = _mm512_set1_ps(0.0f);
    return F16(__builtin_ia32_maxps512_mask(__m512(q), zero, zero, __mmask16(0xffff),
                                            _MM_FROUND_CUR_DIRECTION));
#else
    return q > 0.0f ? q : F16{};
#endif
}

F16 sqrt16(F16 q) {
#if defined(__AVX512F__) && defined(__clang__)
    return F16(_mm512_sqrt_ps(__m512(q)));
#elif defined(__AVX512F__)
    // _mm512_sqrt_ps spelt out, as _mm512_max_ps above (GCC 12 warns on its undefined vector).
    return F16(__builtin_ia32_sqrtps512_mask(__m512(q), _mm512_set1_ps(0.0f), __mmask16(0xffff),
                                             _MM_FROUND_CUR_DIRECTION));
#else
    for (int lane = 0; lane < 16; ++lane)
        q[lane] = std::sqrt(q[lane]);
    return q;
#endif
}

/// K(q) of the cubic spline and of Wendland C2 (their value at r = q h times h^3 over their
/// normalisation), from s = 1 - q^2 in [0, 1]: 0 at s = 0 (q = 1, the support's edge and
/// beyond, which the rows clamp to s = 0).
template <DensityKernel K> F16 shapeOf(F16 s) {
    const F16 q = sqrt16(1.0f - s);
    const F16 rest = 1.0f - q;
    if constexpr (K == DensityKernel::CubicSpline) {
        // Both pieces, then the lanes' own.
        return q <= 0.5f ? kernel::cubicInner(q) : kernel::cubicOuter(rest);
    } else {
        return kernel::wendlandShape(q, rest);
    }
}

/// Lanes 0..7 all v[A], lanes 8..15 all v[B] (GCC's and clang's builtins differ).
template <int A, int B> F16 rowPair(F16 v) {
#if defined(__clang__)
    return __builtin_shufflevector(v, v, A, A, A, A, A, A, A, A, B, B, B, B, B, B, B, B);
#else
    return __builtin_shuffle(v, I16{A, A, A, A, A, A, A, A, B, B, B, B, B, B, B, B});
#endif
}

/// Bit b of the result is set iff v[b] > t, for 64 values.
std::uint64_t aboveBits(const float* v, float t) {
    std::uint64_t bits = 0;
#if defined(__AVX512F__)
    const __m512 threshold = _mm512_set1_ps(t);
    for (int q = 0; q < 4; ++q) {
        const __mmask16 m =
            _mm512_cmp_ps_mask(_mm512_loadu_ps(v + 16 * q), threshold, _CMP_GT_OQ);
        bits |= std::uint64_t(m) << (16 * q);
    }
#else
    for (int b = 0; b < 64; ++b)
        bits |= std::uint64_t(v[b] > t) << b;
#endif
    return bits;
}

/// Accumulates, into one leaf's buffers, the contributions of all binned particles within
/// `reach` blocks, in (x, y) neighbour-column order, then sorted-particle order, so every
/// voxel's sum has the same order whatever the thread count. Leaves must be visited in
/// increasing key order within a column (the column cursors only move forward); a jump to
/// another column or back resets them.
class LeafRasterizer {
public:
    using Mask = openvdb::util::NodeMask<kLeafLog2>;

    LeafRasterizer(const Bins& bins, const KernelConstants& k, int reach, bool withVelocity)
        : mBins(bins), mK(k), mReach(reach), mVelocity(withVelocity),
          mNeighbours(std::size_t((2 * reach + 1) * (2 * reach + 1))) {}

    /// Fills the buffers for the leaf with block key `key`, and `mask` with its voxels whose
    /// density is above the prune threshold; returns false if there are none.
    bool run(std::uint64_t key, Mask& mask) {
        std::fill(mDensity.begin(), mDensity.end(), 0.0f);
        if (mVelocity) {
            std::fill(mWeight.begin(), mWeight.end(), 0.0f);
            for (auto& c : mMomentum)
                std::fill(c.begin(), c.end(), 0.0f);
        }
        const std::int64_t z = blockZ(key);
        if (columnOf(key) != mColumn || z < mZ)
            resetColumn(columnOf(key));
        mZ = z;
        for (Neighbour& nb : mNeighbours) {
            // Blocks of the neighbour column with z in [z - reach, z + reach].
            while (nb.lo < nb.end && blockZ(mBins.keys[nb.lo]) < z - mReach)
                ++nb.lo;
            nb.hi = std::max(nb.hi, nb.lo);
            while (nb.hi < nb.end && blockZ(mBins.keys[nb.hi]) <= z + mReach)
                ++nb.hi;
            for (std::uint32_t b = nb.lo; b < nb.hi; ++b) {
                const int oz = kLeafDim * int(blockZ(mBins.keys[b]) - z);
                const std::uint32_t end = mBins.start[b + 1];
                for (std::uint32_t p = mBins.start[b]; p < end; ++p) {
                    if (!mBins.ellipse.empty()) {
                        if (mVelocity)
                            splatEllipse<true>(p, nb.ox, nb.oy, oz);
                        else
                            splatEllipse<false>(p, nb.ox, nb.oy, oz);
                    } else if (mK.shape == DensityKernel::CubicSpline) {
                        if (mVelocity)
                            splat<true, DensityKernel::CubicSpline>(p, nb.ox, nb.oy, oz);
                        else
                            splat<false, DensityKernel::CubicSpline>(p, nb.ox, nb.oy, oz);
                    } else if (mK.shape == DensityKernel::WendlandC2) {
                        if (mVelocity)
                            splat<true, DensityKernel::WendlandC2>(p, nb.ox, nb.oy, oz);
                        else
                            splat<false, DensityKernel::WendlandC2>(p, nb.ox, nb.oy, oz);
                    } else if (mVelocity)
                        splat<true, DensityKernel::Poly6>(p, nb.ox, nb.oy, oz);
                    else
                        splat<false, DensityKernel::Poly6>(p, nb.ox, nb.oy, oz);
                }
            }
        }
        bool any = false;
        for (int w = 0; w < kLeafSize / 64; ++w) {
            const std::uint64_t bits = aboveBits(mDensity.data() + 64 * w, mK.prune);
            mask.template getWord<std::uint64_t>(openvdb::Index(w)) = bits;
            any |= bits != 0;
        }
        return any;
    }

    /// The density leaf of the last run (values at or below the threshold are 0).
    FloatLeaf* makeDensityLeaf(const Coord& origin, const Mask& mask) const {
        auto* leaf = new FloatLeaf(openvdb::PartialCreate(), origin, 0.0f, false);
        leaf->buffer().allocate();
        float* out = leaf->buffer().data();
        for (int i = 0; i < kLeafSize; ++i)
            out[i] = mDensity[i] > mK.prune ? mDensity[i] : 0.0f;
        leaf->setValueMask(mask);
        return leaf;
    }

    /// The velocity leaf of the last run, on the density leaf's active voxels.
    Vec3fLeaf* makeVelocityLeaf(const Coord& origin, const Mask& mask) const {
        auto* leaf = new Vec3fLeaf(openvdb::PartialCreate(), origin, openvdb::Vec3f(0.0f), false);
        leaf->buffer().allocate();
        openvdb::Vec3f* out = leaf->buffer().data();
        static_assert(sizeof(openvdb::Vec3f) == 3 * sizeof(float), "Vec3f is padded");
        float* xyz = out[0].asPointer();
        for (int i = 0; i < kLeafSize; ++i) {
            const bool on = mDensity[i] > mK.prune && mWeight[i] > 0.0f;
            const float inv = on ? 1.0f / mWeight[i] : 0.0f;
            for (int c = 0; c < 3; ++c)
                xyz[3 * i + c] = on ? mMomentum[c][i] * inv : 0.0f;
        }
        leaf->setValueMask(mask);
        return leaf;
    }

private:
    struct Neighbour {
        int ox = 0, oy = 0;           ///< the column's offset from the leaf, in voxels
        std::uint32_t lo = 0, hi = 0; ///< blocks [lo, hi) of the column reach the leaf
        std::uint32_t end = 0;        ///< the column's blocks end here
    };

    void resetColumn(std::uint64_t column) {
        mColumn = column;
        std::size_t n = 0;
        for (int dx = -mReach; dx <= mReach; ++dx) {
            for (int dy = -mReach; dy <= mReach; ++dy) {
                Neighbour& nb = mNeighbours[n++];
                nb.ox = kLeafDim * dx;
                nb.oy = kLeafDim * dy;
                const std::uint64_t c = column + (std::uint64_t(std::int64_t(dx)) << kKeyBits) +
                                        std::uint64_t(std::int64_t(dy));
                const auto it = std::lower_bound(mBins.columns.begin(), mBins.columns.end(), c);
                nb.lo = nb.hi = nb.end = 0;
                if (it != mBins.columns.end() && *it == c) {
                    const std::size_t i = std::size_t(it - mBins.columns.begin());
                    nb.lo = nb.hi = mBins.columnStart[i];
                    nb.end = mBins.columnStart[i + 1];
                }
            }
        }
    }

    /// Adds the weights @a w of a row pair (16 voxels from @a offset) to the density and, with
    /// velocities, w / rho_j and w v_j / rho_j (@a v: the particle's 4 floats) to the sums.
    template <bool Velocity> void add(int offset, const F16& w, const float* v) {
        float* dens = mDensity.data() + offset;
        store16(dens, load16(dens) + w);
        if (Velocity) {
            float* wsum = mWeight.data() + offset;
            store16(wsum, load16(wsum) + v[3] * w);
            for (int c = 0; c < 3; ++c) {
                float* m = mMomentum[c].data() + offset;
                store16(m, load16(m) + v[c] * w);
            }
        }
    }

    /// Adds sorted particle p, whose block lies (ox, oy, oz) voxels from the leaf's origin.
    template <bool Velocity, DensityKernel Shape>
    void splat(std::uint32_t p, int ox, int oy, int oz) {
        const Local& l = mBins.local[p];
        const int i0 = std::max(0, l.first[0] + ox), i1 = std::min(kLeafDim - 1, l.last[0] + ox);
        const int j0 = std::max(0, l.first[1] + oy), j1 = std::min(kLeafDim - 1, l.last[1] + oy);
        const int k0 = std::max(0, l.first[2] + oz), k1 = std::min(kLeafDim - 1, l.last[2] + oz);
        if (i0 > i1 || j0 > j1 || k0 > k1)
            return;
        // c (1 - r^2/h^2) = c (1 - dx2 - dy2 - dz2) from per-axis distances (voxel index
        // minus the integer block offset minus the local position).
        const F8 dx = (kIota8 - float(ox)) - l.pos[0];
        alignas(32) float a[kLeafDim];
        const F8 av = mK.cube - dx * dx * mK.cubeOverH2;
        std::memcpy(a, &av, sizeof(av));
        const F16 dy = (kIotaZ - float(oy)) - l.pos[1];
        const F16 dz = (kIotaZ - float(oz)) - l.pos[2];
        const F16 dy2 = dy * dy * mK.cubeOverH2;
        const F16 dz2 = dz * dz * mK.cubeOverH2;
        // Rows j = 2 jp, 2 jp + 1 side by side: lanes 0..7 and 8..15.
        F16 dyz[kLeafDim / 2];
        dyz[0] = rowPair<0, 1>(dy2) + dz2;
        dyz[1] = rowPair<2, 3>(dy2) + dz2;
        dyz[2] = rowPair<4, 5>(dy2) + dz2;
        dyz[3] = rowPair<6, 7>(dy2) + dz2;
        const float* v = Velocity ? mBins.vel.data() + 4 * std::size_t(p) : nullptr;
        for (int i = i0; i <= i1; ++i) {
            // All four row pairs of an x slab: a loop over [j0, j1] only would do less
            // arithmetic but mispredict its exit, which measured about 12 % slower.
            for (int jp = 0; jp < kLeafDim / 2; ++jp) {
                // Voxels outside the support get q = +0 and add exactly +0, which keeps the
                // rows branch-free without changing any sum.
                const F16 q = maxZero(a[i] - dyz[jp]);
                F16 w;
                if constexpr (Shape == DensityKernel::Poly6)
                    w = kernel::poly6Shape(q); // (c s)^3: c^3 is the scale
                else
                    w = mK.scale * shapeOf<Shape>(q);
                add<Velocity>((i << (2 * kLeafLog2)) | (jp << (kLeafLog2 + 1)), w, v);
            }
        }
    }

    /// Adds sorted anisotropic particle p: weight scale (1 - q)^3 for q = r^T M r < 1, the
    /// rows computed like splat's, with the cross terms of M.
    template <bool Velocity> void splatEllipse(std::uint32_t p, int ox, int oy, int oz) {
        const Local& l = mBins.local[p];
        const Ellipse& e = mBins.ellipse[p];
        const int i0 = std::max(0, l.first[0] + ox), i1 = std::min(kLeafDim - 1, l.last[0] + ox);
        const int j0 = std::max(0, l.first[1] + oy), j1 = std::min(kLeafDim - 1, l.last[1] + oy);
        const int k0 = std::max(0, l.first[2] + oz), k1 = std::min(kLeafDim - 1, l.last[2] + oz);
        if (i0 > i1 || j0 > j1 || k0 > k1)
            return;
        const F16 dz = (kIotaZ - float(oz)) - l.pos[2];
        // Per row pair: the part of q without x (t), and the coefficient of dx (u).
        F16 t[kLeafDim / 2], u[kLeafDim / 2];
        const int jp0 = j0 / 2, jp1 = j1 / 2;
        for (int jp = jp0; jp <= jp1; ++jp) {
            F16 dy;
            for (int lane = 0; lane < 16; ++lane)
                dy[lane] = float(2 * jp + lane / 8 - oy) - l.pos[1];
            t[jp] = e.m[1] * dy * dy + e.m[2] * dz * dz + e.m[5] * dy * dz;
            u[jp] = e.m[3] * dy + e.m[4] * dz;
        }
        const float* v = Velocity ? mBins.vel.data() + 4 * std::size_t(p) : nullptr;
        for (int i = i0; i <= i1; ++i) {
            const float dx = float(i - ox) - l.pos[0];
            const float xx = 1.0f - e.m[0] * dx * dx;
            for (int jp = jp0; jp <= jp1; ++jp) {
                // Voxels outside the support, or outside [k0, k1] rows, add exactly +0.
                const F16 q = maxZero(xx - t[jp] - dx * u[jp]);
                const F16 w = e.scale * kernel::poly6Shape(q);
                add<Velocity>((i << (2 * kLeafLog2)) | (jp << (kLeafLog2 + 1)), w, v);
            }
        }
    }

    const Bins& mBins;
    const KernelConstants mK;
    const int mReach;
    const bool mVelocity;
    std::uint64_t mColumn = ~std::uint64_t(0);
    std::int64_t mZ = 0;
    std::vector<Neighbour> mNeighbours;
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

    const KernelConstants constants(s);
    // Anisotropic kernels sit on their smoothed centres; no ellipsoid reaches beyond h, so
    // the isotropic reach bounds the leaves they touch.
    Ellipsoids ellipsoids;
    ParticleView centred = view;
    if (s.kernel == SurfaceKernel::Anisotropic) {
        ellipsoids = computeEllipsoids(view, s.supportRadius, s.anisotropy);
        centred.positions = ellipsoids.centres.data();
    }
    const Bins bins =
        binParticles(centred, s, constants.reachVoxels, withVelocity,
                     s.kernel == SurfaceKernel::Anisotropic ? &ellipsoids : nullptr);
    const int reach = constants.reachBlocks();
    const std::vector<std::uint64_t> leaves = candidateLeaves(bins.keys, reach);

    // A share makes the leaves whose origin lies in its interval of the share axis.
    auto mine = [&](std::uint64_t key) {
        if (s.shareAxis < 0) return true;
        const double at = double(leafOrigin(key)[s.shareAxis]) * double(s.voxelSize);
        return at >= s.shareFrom && at < s.shareTo;
    };
    std::vector<std::unique_ptr<FloatLeaf>> densityLeaves(leaves.size());
    std::vector<std::unique_ptr<Vec3fLeaf>> velLeaves(withVelocity ? leaves.size() : 0);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, leaves.size(), 16),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                          // Heap-allocated: the buffers are 10 KB.
                          auto raster = std::make_unique<LeafRasterizer>(bins, constants, reach,
                                                                         withVelocity);
                          LeafRasterizer::Mask mask;
                          for (std::size_t l = r.begin(); l < r.end(); ++l) {
                              if (!mine(leaves[l]))
                                  continue; // another process's share
                              if (!raster->run(leaves[l], mask))
                                  continue;
                              const Coord origin = leafOrigin(leaves[l]);
                              densityLeaves[l].reset(raster->makeDensityLeaf(origin, mask));
                              if (withVelocity)
                                  velLeaves[l].reset(raster->makeVelocityLeaf(origin, mask));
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

namespace {

/// A leaf as bytes, exactly: its origin, its active-voxel mask and all 512 values (inactive
/// ones too, which the frame file keeps).
template <typename Leaf>
void packLeaf(const Leaf& leaf, std::string& out) {
    const Coord origin = leaf.origin();
    const std::int32_t xyz[3] = {origin.x(), origin.y(), origin.z()};
    std::string mask(kLeafSize / 8, '\0'); // bit i of byte i / 8: voxel i is active
    for (auto on = leaf.getValueMask().beginOn(); on; ++on)
        mask[on.pos() / 8] = char(mask[on.pos() / 8] | (1 << (on.pos() % 8)));
    out.append(reinterpret_cast<const char*>(xyz), sizeof xyz);
    out += mask;
    out.append(reinterpret_cast<const char*>(leaf.buffer().data()),
               kLeafSize * sizeof(typename Leaf::ValueType));
}

template <typename Leaf>
std::size_t unpackLeaf(const std::string& in, std::size_t at, typename Leaf::ValueType background,
                       std::unique_ptr<Leaf>& leaf) {
    using Value = typename Leaf::ValueType;
    constexpr std::size_t kOrigin = 3 * sizeof(std::int32_t), kMask = kLeafSize / 8;
    if (in.size() < at || in.size() - at < kOrigin + kMask + kLeafSize * sizeof(Value))
        throw RasterError("the leaves of another share are cut short");
    const char* p = in.data() + at;
    std::int32_t x = 0, y = 0, z = 0;
    std::memcpy(&x, p, sizeof x);
    std::memcpy(&y, p + 4, sizeof y);
    std::memcpy(&z, p + 8, sizeof z);
    leaf = std::make_unique<Leaf>(Coord(x, y, z), background);
    const unsigned char* mask = reinterpret_cast<const unsigned char*>(p + kOrigin);
    Value* values = leaf->buffer().data();
    std::memcpy(static_cast<void*>(values), p + kOrigin + kMask, kLeafSize * sizeof(Value));
    for (int i = 0; i < kLeafSize; ++i)
        if ((mask[i / 8] >> (i % 8)) & 1u)
            leaf->setActiveState(openvdb::Index(i), true);
    return at + kOrigin + kMask + kLeafSize * sizeof(Value);
}

} // namespace

std::string packLeaves(const RasterGrids& grids) {
    // [density leaf count][density leaves][vel leaf count][vel leaves]
    std::string out;
    auto packTree = [&out](const auto& tree) {
        const std::uint64_t count = tree.leafCount();
        out.append(reinterpret_cast<const char*>(&count), sizeof count);
        for (auto leaf = tree.cbeginLeaf(); leaf; ++leaf) packLeaf(*leaf, out);
    };
    packTree(grids.density->tree());
    if (grids.vel)
        packTree(grids.vel->tree());
    return out;
}

void mergeLeaves(RasterGrids& grids, const std::string& packed) {
    std::size_t at = 0;
    auto mergeTree = [&](auto& tree) {
        using Leaf = typename std::decay_t<decltype(tree)>::LeafNodeType;
        std::uint64_t count = 0;
        if (at + sizeof count > packed.size())
            throw RasterError("the leaves of another share are cut short");
        std::memcpy(&count, &packed[at], sizeof count);
        at += sizeof count;
        for (std::uint64_t k = 0; k < count; ++k) {
            std::unique_ptr<Leaf> leaf;
            at = unpackLeaf(packed, at, tree.background(), leaf);
            if (tree.probeConstLeaf(leaf->origin()))
                throw RasterError("the leaves of two shares overlap");
            tree.addLeaf(leaf.release());
        }
    };
    mergeTree(grids.density->tree());
    if (grids.vel)
        mergeTree(grids.vel->tree());
    if (at != packed.size())
        throw RasterError("the leaves of another share hold more than their grids");
}

RasterGrids rasterize(const ParticleView& view, const RasterSettings& settings) {
    return rasterizeImpl(view, settings, true);
}

openvdb::FloatGrid::Ptr rasterizeDensity(const ParticleView& view, const RasterSettings& settings) {
    return rasterizeImpl(view, settings, false).density;
}

ShareReach shareReach(const RasterSettings& settings) {
    validate(settings);
    const double voxel = double(settings.voxelSize);
    // A leaf's voxels lie within 7 voxels above its origin; a particle reaches the voxels
    // within its support (the rows' margin included), plus a voxel for rounding.
    double reach = double(KernelConstants(settings).reachVoxels) * voxel + voxel;
    if (settings.kernel == SurfaceKernel::Anisotropic) {
        // Anisotropy.cc: a kernel centre moves at most the neighbourhood radius R from its
        // particle (the inflating step up to 3 R more), and a particle's ellipsoid is made
        // from the particles of the 5^3 cells of R / 2 around its own, within 1.5 R of it
        // along each axis (with inflation, their ellipsoids' too: 3 R).
        const double radius =
            double(settings.anisotropy.radiusFactor) * double(settings.supportRadius);
        reach += settings.anisotropy.inflation < 0.0f ? 7.0 * radius : 2.5 * radius;
    }
    return {reach, reach + double(kLeafDim - 1) * voxel};
}

} // namespace sph::volume
