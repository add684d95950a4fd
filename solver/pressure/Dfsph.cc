#include "Dfsph.h"

#include "../Scene.h"

#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

namespace sph {
namespace {

/// Jacobi relaxation: the DFSPH factor is the diagonal of the operator, and a full step
/// overshoots where neighbourhoods overlap (at most this; jacobiRelaxation()).
constexpr float kRelaxation = 0.5f;
/// The share of the lattice's stability limit that jacobiRelaxation() allows.
constexpr double kRelaxationMargin = 0.8;
/// Samples of the Brillouin zone's octant [0, pi / d]^3 per axis (the symbol is even in each
/// component of k, as the lattice neighbourhood is symmetric).
constexpr int kZoneSamples = 21;
/// The share of the last sub-step's values a solve starts from, where the particle is
/// compressed (or compressing) before the solve.
constexpr float kWarmStart = 0.5f;
/// Fewer neighbours (fluid and boundary, itself not counted) than this and a particle's
/// divergence does not count towards the divergence solve's error: at a free surface the
/// velocity field of an incomplete neighbourhood is not meant to be divergence-free.
constexpr std::uint32_t kFullNeighbourhood = 20;
/// Fewer neighbours than this (a fifth of a full neighbourhood) and a particle is a splash:
/// the position correction's velocity solve leaves it alone.
constexpr std::uint32_t kSplashNeighbourhood = 7;
/// A diagonal below this share of a full neighbourhood's is an isolated particle: no value.
constexpr float kTinyDiagonal = 1e-6f;
/// Rounds of the active set (each with its conjugate gradients) before projected Jacobi.
constexpr int kActiveSetRounds = 3;

/// A particle's neighbours, fluid and boundary, itself not counted.
std::uint32_t neighbourCount(const StepContext& ctx, std::size_t i) {
    return ctx.fluidNeighbors.count(i) - 1 + ctx.boundaryNeighbors.count(i);
}

/// What the solver sees of the processes (Partition.h): alone when the context has none.
const Partition& partitionOf(const StepContext& ctx) {
    static const Partition alone;
    return ctx.partition ? *ctx.partition : alone;
}

/// The sum over the whole fluid of per-particle values: layer by layer, the same bits for
/// any number of threads and processes (Partition::sum).
double fluidSum(const StepContext& ctx, const std::vector<float>& values) {
    return partitionOf(ctx).sum(values);
}

/// The number of the whole fluid's particles.
double fluidCount(const StepContext& ctx) {
    return static_cast<double>(partitionOf(ctx).count(ctx.fluid.size()));
}

/// A neighbour of a particle inside the lattice of spacing d: its offset in spacings and
/// V grad W of it (V = d^3), for the lattice's neighbours whose gradient is not zero.
struct LatticeNeighbour {
    Eigen::Vector3d offset;
    Vec3 grad;
};

std::vector<LatticeNeighbour> latticeNeighbours(const Kernels& k, float d) {
    const float volume = d * d * d;
    const int reach = static_cast<int>(std::ceil(k.h() / d));
    std::vector<LatticeNeighbour> out;
    for (int z = -reach; z <= reach; ++z)
        for (int y = -reach; y <= reach; ++y)
            for (int x = -reach; x <= reach; ++x) {
                const Vec3 r = Vec3(x, y, z) * d;
                const Vec3 g = r * (volume * k.gradFactor(r.norm()));
                if (g != Vec3::Zero())
                    out.push_back({Eigen::Vector3d(x, y, z), g});
            }
    return out;
}

} // namespace

float jacobiRelaxation(const Kernels& k, float spacing) {
    const std::vector<LatticeNeighbour> lattice = latticeNeighbours(k, spacing);
    double diagonal = 0.0;
    for (const LatticeNeighbour& n : lattice)
        diagonal += static_cast<double>(n.grad.squaredNorm());
    double largest = 0.0;
    for (int a = 0; a < kZoneSamples; ++a)
        for (int b = 0; b < kZoneSamples; ++b)
            for (int c = 0; c < kZoneSamples; ++c) {
                const Eigen::Vector3d kd = Eigen::Vector3d(a, b, c) * (M_PI / (kZoneSamples - 1));
                Eigen::Vector3d S = Eigen::Vector3d::Zero();
                for (const LatticeNeighbour& n : lattice)
                    S += std::sin(kd.dot(n.offset)) * n.grad.cast<double>();
                largest = std::max(largest, S.squaredNorm());
            }
    if (!(largest > 0.0)) return kRelaxation;
    return static_cast<float>(
        std::min<double>(kRelaxation, kRelaxationMargin * 2.0 * diagonal / largest));
}

Dfsph::Dfsph(const Scene& scene, FluidParticles& fluid)
    : mRho0(scene.fluid.restDensity), mSpacing(scene.particleSpacing),
      mCfl(scene.pressure.cflNumber), mMaxDensityError(scene.pressure.maxDensityError / 100.0f),
      mMaxDivergenceError(scene.pressure.maxDivergenceError / 100.0f),
      mMinIterations(scene.pressure.minIterations), mMaxIterations(scene.pressure.maxIterations),
      mMaxDivergenceIterations(scene.pressure.maxDivergenceIterations),
      mPositionCorrection(scene.pressure.densityCorrection == DensityCorrection::Position),
      mMaxDt(scene.time.maxTimeStep), mGravity(scene.gravity),
      mKinematicViscosity(std::max(scene.fluid.viscosity, scene.fluid.boundaryViscosity) /
                          scene.fluid.restDensity) {
    mPressureField = fluid.carried.add("dfsph.pressure", 0.0f);
    mDivergenceField = fluid.carried.add("dfsph.divergence", 0.0f);
    // The diagonal of a particle inside the initial lattice, the scale of kTinyDiagonal.
    const Kernels k(scene.supportRadius(), scene.kernelType);
    double squares = 0.0;
    for (const LatticeNeighbour& n : latticeNeighbours(k, scene.particleSpacing))
        squares += n.grad.squaredNorm();
    mDiagonalScale = static_cast<float>(squares);
    mRelaxation = jacobiRelaxation(k, scene.particleSpacing);
}

void Dfsph::findDensities(StepContext& ctx) {
    // The summed densities (the sums of sumDensities(), Density.h; the compiler's rounding
    // of them can differ in the last bit) in the same pass as the kernel gradients of every
    // pair, which need the same distances.
    FluidParticles& f = ctx.fluid;
    const BoundaryParticles& bd = ctx.boundary;
    const std::size_t n = f.size();
    const float volume = ctx.mass / mRho0, invRho0 = 1.0f / mRho0;
    mFluidBegin.resize(n + 1);
    mBoundaryBegin.resize(n + 1);
    mFluidBegin[0] = mBoundaryBegin[0] = 0;
    for (std::size_t i = 0; i < n; ++i) {
        mFluidBegin[i + 1] = mFluidBegin[i] + ctx.fluidNeighbors.count(i);
        mBoundaryBegin[i + 1] = mBoundaryBegin[i] + ctx.boundaryNeighbors.count(i);
    }
    mFluidFactor.resize(mFluidBegin[n]);
    mBoundaryGrad.resize(mBoundaryBegin[n]);
    mWallPush.resize(n);
    mWallHydro.resize(n);
    mDiagonal.resize(n);
    mFull.resize(n);
    const std::vector<float>& pi = f.carried[mPressureField];
    const bool moving = ctx.boundaryMoves;
    const float mass = ctx.mass;
    ctx.kernels.visit([&](auto W, auto gradFactor) {
        forEachParticle(n, [&](std::size_t i) {
            const Vec3 xi = f.x[i];
            Vec3 sum = Vec3::Zero();
            float squares = 0.0f, rho = 0.0f, rhoB = 0.0f;
            const std::uint32_t* nb = ctx.fluidNeighbors.data(i);
            float* w = mFluidFactor.data() + mFluidBegin[i];
            for (std::uint32_t c = 0, e = ctx.fluidNeighbors.count(i); c < e; ++c) {
                const Vec3 r = xi - f.x[nb[c]];
                const float r2 = r.squaredNorm();
                rho += W(r2);
                w[c] = volume * gradFactor(std::sqrt(r2));
                const Vec3 g = r * w[c];
                sum += g;
                squares += g.squaredNorm();
            }
            rho *= mass;
            // Walls mirror the fluid (Adami et al. 2012): a wall particle's pressure is the
            // particle's own plus the hydrostatic difference, pi_b = pi_i + (g - a_b) .
            // (x_b - x_i), where that is positive with the last solve's pi_i; there the pair
            // counts twice (the particle and its mirror image) in the pressure force and in
            // the compression, so the operator stays symmetric, and the hydrostatic part is
            // a known acceleration, -sum_b V_b (g - a_b) . (x_b - x_i) grad W_ib. Elsewhere
            // the wall particle has no pressure and counts once (Akinci et al. 2012).
            // The stored per-pair gradient carries the pair's factor.
            Vec3 push = Vec3::Zero(), hydro = Vec3::Zero();
            const std::uint32_t* bn = ctx.boundaryNeighbors.data(i);
            Vec3* gb = mBoundaryGrad.data() + mBoundaryBegin[i];
            for (std::uint32_t c = 0, e = ctx.boundaryNeighbors.count(i); c < e; ++c) {
                const std::uint32_t b = bn[c];
                const Vec3 r = xi - bd.x[b];
                const float r2 = r.squaredNorm();
                rhoB += bd.psi[b] * W(r2);
                const Vec3 grad = r * (bd.psi[b] * invRho0 * gradFactor(std::sqrt(r2)));
                // The solves see the wall along its normal only (free slip: a flat wall's
                // gradients sum to its normal in the continuum; what a lattice adds along
                // the wall changes sign from cell to cell and resisted sliding past it).
                // The hydrostatic part keeps the whole gradient: the mirrored fluid's
                // pressure does rise along a wall, and holds up the water beside it.
                const Vec3& normal = bd.n[b];
                const Vec3 slip =
                    normal.squaredNorm() > 0.0f ? Vec3(normal * normal.dot(grad)) : grad;
                const Vec3 load = moving ? Vec3(mGravity - bd.a[b]) : mGravity;
                const float dp = -load.dot(r); // (g - a_b) . (x_b - x_i)
                if (pi[i] + dp > 0.0f) {
                    gb[c] = 2.0f * slip;
                    hydro -= grad * dp;
                } else {
                    gb[c] = slip;
                }
                push += gb[c];
            }
            mWallPush[i] = push;
            mWallHydro[i] = hydro;
            mDiagonal[i] = (sum + push).squaredNorm() + squares;
            mFull[i] = neighbourCount(ctx, i) >= kFullNeighbourhood;
            f.rho[i] = rho + rhoB;
        });
    });
    refreshHalo(ctx, f.rho); // the viscosity and surface tension read the neighbours'.
    // p = pi rho^2 / rho0 with the last solve's pi (for the frames and statistics).
    forEachParticle(n, [&](std::size_t i) { f.p[i] = pi[i] * f.rho[i] * f.rho[i] * invRho0; });
}

void Dfsph::densityRates(const StepContext& ctx) {
    // D rho~_i / Dt = sum_j V (v_i - v_j) . grad W_ij + sum_b V_b (v_i - v_b) . grad W_ib,
    // each wall pair with its factor.
    const FluidParticles& f = ctx.fluid;
    const BoundaryParticles& bd = ctx.boundary;
    const std::size_t n = f.size();
    mSource.resize(n);
    forEachParticle(n, [&](std::size_t i) {
        const Vec3 xi = f.x[i], vi = f.v[i];
        float rate = 0.0f;
        const std::uint32_t* nb = ctx.fluidNeighbors.data(i);
        const float* w = mFluidFactor.data() + mFluidBegin[i];
        for (std::uint32_t c = 0, e = ctx.fluidNeighbors.count(i); c < e; ++c) {
            const std::uint32_t j = nb[c];
            rate += (vi - f.v[j]).dot(xi - f.x[j]) * w[c];
        }
        if (ctx.boundaryMoves) {
            const std::uint32_t* bn = ctx.boundaryNeighbors.data(i);
            const Vec3* gb = mBoundaryGrad.data() + mBoundaryBegin[i];
            for (std::uint32_t c = 0, e = ctx.boundaryNeighbors.count(i); c < e; ++c)
                rate += (vi - bd.v[bn[c]]).dot(gb[c]);
        } else {
            rate += vi.dot(mWallPush[i]);
        }
        mSource[i] = rate;
    });
}

void Dfsph::moves(const StepContext& ctx, std::vector<float>& y, std::vector<Vec3>& out) {
    // What values y do: m_i = -sum_j (y_i + y_j) V grad W_ij - y_i sum_b k_b V_b grad W_ib,
    // the symmetric pressure gradient, against the walls with the pairs' factors k_b.
    const std::size_t n = ctx.fluid.size();
    const std::vector<Vec3>& x = ctx.fluid.x;
    refreshHalo(ctx, y); // the halo's values from their owners: the sums read them
    out.resize(n);
    forEachParticle(n, [&](std::size_t i) {
        const float yi = y[i];
        const Vec3 xi = x[i];
        Vec3 m = -yi * mWallPush[i];
        const std::uint32_t* nb = ctx.fluidNeighbors.data(i);
        const float* w = mFluidFactor.data() + mFluidBegin[i];
        for (std::uint32_t c = 0, e = ctx.fluidNeighbors.count(i); c < e; ++c) {
            const std::uint32_t j = nb[c];
            m -= (xi - x[j]) * ((yi + y[j]) * w[c]);
        }
        out[i] = m;
    });
    refreshHalo(ctx, out);
}

void Dfsph::apply(const StepContext& ctx, std::vector<float>& y, std::vector<float>& out,
                  std::vector<Vec3>& move) {
    // (A y)_i = sum_j V (m_i - m_j) . grad W_ij + m_i . sum_b k_b V_b grad W_ib, the density
    // change (or its rate) that the moves m of y make. A = -G^T G with G the moves: symmetric
    // and negative semi-definite, its diagonal -mDiagonal.
    moves(ctx, y, move);
    const std::size_t n = ctx.fluid.size();
    out.resize(n);
    const std::vector<Vec3>& x = ctx.fluid.x;
    forEachParticle(n, [&](std::size_t i) {
        const Vec3 mi = move[i], xi = x[i];
        float change = mi.dot(mWallPush[i]);
        const std::uint32_t* nb = ctx.fluidNeighbors.data(i);
        const float* w = mFluidFactor.data() + mFluidBegin[i];
        for (std::uint32_t c = 0, e = ctx.fluidNeighbors.count(i); c < e; ++c) {
            const std::uint32_t j = nb[c];
            change += (mi - move[j]).dot(xi - x[j]) * w[c];
        }
        out[i] = change;
    });
}

double Dfsph::compressionError(const StepContext& ctx, bool fullOnly) {
    // The mean compression (or compression rate) left, as Bender and Koschier measure it.
    const std::size_t n = ctx.fluid.size();
    forEachParticle(n, [&](std::size_t i) {
        mError[i] = (!fullOnly || mFull[i]) ? std::max(mResidual[i], 0.0f) : 0.0f;
    });
    const double count = fluidCount(ctx);
    return count > 0.0 ? fluidSum(ctx, mError) / count : 0.0;
}

void Dfsph::residual(const StepContext& ctx) {
    apply(ctx, mValue, mResidual, mMove);
    forEachParticle(mResidual.size(), [&](std::size_t i) { mResidual[i] += mSource[i]; });
}

void Dfsph::solve(const StepContext& ctx, float tolerance, int minIterations, int maxIterations,
                  bool fullOnly, std::uint64_t& solves, std::uint64_t& iterationCount) {
    // y >= 0 with r(y) = s + A y <= 0 and y r = 0 (a linear complementarity problem).
    // 1. Conjugate gradients, preconditioned by the diagonal, on a primal-dual active set:
    //    the particles that a full Jacobi step would leave a positive value push, A y = -s
    //    there, y = 0 elsewhere (so the under-dense particles of a free surface do not);
    //    up to kActiveSetRounds sets. They take the pressure's smooth part (its hydrostatic
    //    slope), which a Jacobi iteration corrects only a little per sweep.
    // 2. Projected Jacobi (Bender and Koschier's iteration, relaxed) for what is left:
    //    values that came out negative are zero, particles still compressed get one.
    // Each iteration of either is one application of A (two passes over the neighbours).
    const std::size_t n = ctx.fluid.size();
    const float tiny = kTinyDiagonal * mDiagonalScale;
    std::vector<float>& y = mValue;
    std::vector<float>& r = mResidual;
    mError.resize(n);
    mDot.resize(n);
    mActive.resize(n);
    mDirection.resize(n);
    mPreconditioned.resize(n);
    auto dot = [&](const std::vector<float>& a, const std::vector<float>& b) {
        forEachParticle(n, [&](std::size_t i) { mError[i] = mActive[i] ? a[i] * b[i] : 0.0f; });
        return fluidSum(ctx, mError);
    };
    const Partition& part = partitionOf(ctx);
    const std::size_t ownFirst = part.begin(), ownLast = part.end(n);
    // How many of this process's own particles pass @a test, over the whole fluid, so that
    // every process takes the same branch.
    auto countOwned = [&](const auto& test) {
        std::atomic<std::uint64_t> here{0};
        forEachParticle(n, [&](std::size_t i) {
            if (test(i) && i >= ownFirst && i < ownLast)
                here.fetch_add(1, std::memory_order_relaxed);
        });
        return part.sum(here.load());
    };
    int iterations = 0;
    if (countOwned([&](std::size_t i) { return y[i] != 0.0f; }) > 0) {
        residual(ctx);
    } else { // no values: r = s, and they move nothing
        r = mSource;
        mMove.assign(n, Vec3::Zero());
    }
    // The first set (primal-dual, as every set: where a full Jacobi step would leave a
    // positive value). The values off it keep theirs through the first round's gradients and
    // become zero with the next set: zeroing them now would cost one more residual.
    forEachParticle(n, [&](std::size_t i) {
        mActive[i] = mDiagonal[i] > tiny && y[i] + r[i] / mDiagonal[i] > 0.0f;
    });
    const int cgLimit = maxIterations / 2;
    for (int round = 0; round < kActiveSetRounds && iterations < cgLimit; ++round) {
        if (compressionError(ctx, fullOnly) <= tolerance && iterations >= minIterations) break;
        forEachParticle(n, [&](std::size_t i) {
            mPreconditioned[i] = mActive[i] ? r[i] / mDiagonal[i] : 0.0f;
            mDirection[i] = mPreconditioned[i];
        });
        // M = -A on the set, M y = s: r = s + A y is its residual. A p is computed for every
        // particle, so r (and the moves of y) follow y everywhere, off the set too.
        double rz = dot(r, mPreconditioned);
        while (iterations < cgLimit && rz > 0.0) {
            apply(ctx, mDirection, mProduct, mDirectionMove); // A p; M p = -A p
            const double pMp = -dot(mDirection, mProduct);
            if (!(pMp > 0.0)) break;
            const float alpha = static_cast<float>(rz / pMp);
            forEachParticle(n, [&](std::size_t i) {
                r[i] += alpha * mProduct[i];
                mMove[i] += alpha * mDirectionMove[i];
                if (!mActive[i]) {
                    mError[i] = mDot[i] = 0.0f;
                    return;
                }
                y[i] += alpha * mDirection[i];
                mPreconditioned[i] = r[i] / mDiagonal[i];
                mError[i] = (!fullOnly || mFull[i]) ? std::abs(r[i]) : 0.0f;
                mDot[i] = r[i] * mPreconditioned[i];
            });
            ++iterations;
            if (fluidSum(ctx, mError) <= 0.5 * tolerance * fluidCount(ctx)) break;
            const double rzNew = fluidSum(ctx, mDot);
            const float beta = static_cast<float>(rzNew / rz);
            rz = rzNew;
            forEachParticle(n, [&](std::size_t i) {
                mDirection[i] = mActive[i] ? mPreconditioned[i] + beta * mDirection[i] : 0.0f;
            });
        }
        // Values that came out negative are zero, and unless this was the last round, the
        // next set (primal-dual: the particles that a full Jacobi step from these values
        // would leave a positive value, judged before the clamp) is zero off it; then one
        // residual for both changes.
        const bool last = round + 1 == kActiveSetRounds || iterations >= cgLimit;
        // changed also counts values off the set that this round kept and that now become
        // zero: the set's system is then no longer solved, even if the set stays.
        std::atomic<std::uint64_t> changedHere{0}, zeroedHere{0};
        forEachParticle(n, [&](std::size_t i) {
            const bool owned = i >= ownFirst && i < ownLast;
            if (owned && !mActive[i] && y[i] != 0.0f)
                changedHere.fetch_add(1, std::memory_order_relaxed);
            bool active = mActive[i];
            if (!last) {
                active = mDiagonal[i] > tiny && y[i] + r[i] / mDiagonal[i] > 0.0f;
                if (active != static_cast<bool>(mActive[i]) && owned)
                    changedHere.fetch_add(1, std::memory_order_relaxed);
                mActive[i] = active;
            }
            if ((!active || y[i] < 0.0f) && y[i] != 0.0f) {
                y[i] = 0.0f;
                if (owned) zeroedHere.fetch_add(1, std::memory_order_relaxed);
            }
        });
        if (part.sum(zeroedHere.load()) > 0) residual(ctx);
        if (part.sum(changedHere.load()) == 0) break; // the set stays: on to Jacobi
    }
    double error = compressionError(ctx, fullOnly);
    while ((error > tolerance || iterations < minIterations) && iterations < maxIterations) {
        forEachParticle(n, [&](std::size_t i) {
            if (mDiagonal[i] > tiny)
                y[i] = std::max(y[i] + mRelaxation * r[i] / mDiagonal[i], 0.0f);
        });
        ++iterations;
        residual(ctx);
        error = compressionError(ctx, fullOnly);
    }
    // mMove is that of y: residual() computed it, or the conjugate gradients followed it.
    // (The halo's y may then differ from its owners' in the last bits: the next sub-step's
    // distribution fetches the halo's carried values afresh.)
    solves += 1;
    iterationCount += static_cast<std::uint64_t>(iterations);
    mCounters.unconverged += error > tolerance ? 1 : 0;
}

void Dfsph::beginStep(StepContext& ctx) {
    // With the position correction, advance()'s velocity solve takes the divergence solve's
    // place: the same projection, after the non-pressure forces instead of before them.
    if (mMaxDivergenceIterations <= 0 || mPositionCorrection)
        return;
    // The divergence solve: D rho~ / Dt + A psi = 0 where compressing, psi >= 0, with the
    // error tolerance eta_v / dt of a sub-step at the current speeds.
    FluidParticles& f = ctx.fluid;
    const std::size_t n = f.size();
    densityRates(ctx);
    std::vector<float>& stored = f.carried[mDivergenceField];
    mValue.resize(n);
    forEachParticle(n, [&](std::size_t i) {
        mValue[i] = mSource[i] > 0.0f ? kWarmStart * stored[i] : 0.0f;
    });
    const double dtRef = std::min(cflStep(ctx, 0.0f), mMaxDt);
    solve(ctx, static_cast<float>(mMaxDivergenceError / dtRef), 1, mMaxDivergenceIterations, true,
          mCounters.divergenceSolves, mCounters.divergenceIterations);
    forEachParticle(n, [&](std::size_t i) {
        f.v[i] += mMove[i];
        stored[i] = mValue[i];
    });
}

void Dfsph::advance(StepContext& ctx, double dt) {
    // The constant-density solve: rho~*_i - 1 + A q = 0 where compressed, q = dt^2 pi >= 0,
    // with rho~* = rho~ + dt D rho~ / Dt the density that the velocities after the
    // non-pressure forces (and the walls' hydrostatic push) would give.
    FluidParticles& f = ctx.fluid;
    const std::size_t n = f.size();
    const float h = static_cast<float>(dt), h2 = h * h, invRho0 = 1.0f / mRho0;
    forEachParticle(n, [&](std::size_t i) { f.v[i] += h * mWallHydro[i]; });
    densityRates(ctx);
    std::vector<float>& pi = f.carried[mPressureField];
    mValue.resize(n);
    if (mPositionCorrection)
        mRate.resize(n);
    forEachParticle(n, [&](std::size_t i) {
        if (mPositionCorrection)
            mRate[i] = h * mSource[i];
        mSource[i] = f.rho[i] * invRho0 + h * mSource[i] - 1.0f;
        mValue[i] = mSource[i] > 0.0f ? kWarmStart * h2 * pi[i] : 0.0f;
    });
    solve(ctx, mMaxDensityError, mMinIterations, mMaxIterations, false, mCounters.pressureSolves,
          mCounters.pressureIterations);
    const float invH = 1.0f / h, invH2 = 1.0f / h2;
    forEachParticle(n, [&](std::size_t i) {
        if (!mPositionCorrection)
            f.v[i] += mMove[i] * invH;
        pi[i] = mValue[i] * invH2;
        f.p[i] = pi[i] * f.rho[i] * f.rho[i] * invRho0;
    });
    if (!mPositionCorrection)
        return;
    // Post-stabilisation (Cline and Pai 2003): the particles move by the constant-density
    // solve's moves, but keep only the velocity of the compression rate's projection, the
    // same problem with the source dt D rho~ / Dt alone (from the first solve's values, which
    // differ from its solution only by the density error's part). The correction of the
    // density error, which the velocity form keeps as motion, then adds no kinetic energy.
    // Splash particles (fewer than kSplashNeighbourhood neighbours) stay off the second
    // solve's sets (the source -1, expanding by their whole volume in the sub-step, keeps
    // them off): a pair of them closing in on each other is a nearly singular block of its
    // own, which the conjugate gradients' global steps can leave at tens of metres a second.
    mCorrection.resize(n);
    forEachParticle(n, [&](std::size_t i) {
        mCorrection[i] = mMove[i];
        mSource[i] = neighbourCount(ctx, i) < kSplashNeighbourhood ? -1.0f : mRate[i];
    });
    solve(ctx, mMaxDensityError, 1, mMaxIterations, false, mCounters.divergenceSolves,
          mCounters.divergenceIterations);
    forEachParticle(n, [&](std::size_t i) {
        const Vec3 kept = mMove[i] * invH;
        mCorrection[i] = mCorrection[i] * invH - kept;
        f.v[i] += kept + mCorrection[i];
    });
}

std::string Dfsph::notDistributable() const {
    // Not bit-identical to one process once (last-bit differences from the first frame, not
    // reproduced since, not explained), so refused rather than run.
    if (!mPositionCorrection)
        return {};
    return "/pressure/densityCorrection: \"position\" runs on one process only (on several "
           "its frames differ in the last bits from one process's; docs/parallel.md)";
}

void Dfsph::endMove(StepContext& ctx) {
    if (!mPositionCorrection)
        return;
    FluidParticles& f = ctx.fluid;
    const Partition& part = partitionOf(ctx);
    const std::size_t first = part.begin();
    forEachParticle(part.end(f.size()) - first,
                    [&](std::size_t k) { f.v[first + k] -= mCorrection[first + k]; });
}

double Dfsph::cflStep(const StepContext& ctx, float maxAcceleration) const {
    // The largest displacement of a sub-step, v dt + a dt^2, is at most mCfl spacings.
    const FluidParticles& f = ctx.fluid;
    const Partition& p = partitionOf(ctx);
    auto fastest = [](const std::vector<Vec3>& v, std::size_t begin, std::size_t end) {
        return tbb::parallel_reduce(
            tbb::blocked_range<std::size_t>(begin, end, 4096), 0.0f,
            [&](const tbb::blocked_range<std::size_t>& r, float acc) {
                for (std::size_t i = r.begin(); i != r.end(); ++i)
                    acc = std::max(acc, v[i].squaredNorm());
                return acc;
            },
            [](float a, float b) { return std::max(a, b); });
    };
    // The whole fluid's fastest (the boundary is the same on every process).
    float v2 = p.max(fastest(f.v, p.begin(), p.end(f.size())));
    if (ctx.boundaryMoves) v2 = std::max(v2, fastest(ctx.boundary.v, 0, ctx.boundary.size()));
    const double v = std::sqrt(static_cast<double>(v2)), a = maxAcceleration;
    const double reach = static_cast<double>(mCfl) * mSpacing;
    if (v <= 0.0 && a <= 0.0) return std::numeric_limits<double>::infinity();
    // The positive root of a dt^2 + v dt = reach, in the form without cancellation.
    return 2.0 * reach / (v + std::sqrt(v * v + 4.0 * a * reach));
}

double Dfsph::timeStep(const StepContext& ctx, float maxAcceleration, double maxDt) const {
    double dt = cflStep(ctx, maxAcceleration);
    // Explicit viscosity's own bound (as for WCSPH, TimeStep.h).
    if (mKinematicViscosity > 0.0) {
        const double h = ctx.kernels.h();
        dt = std::min(dt, 0.125 * 0.25 * h * h / mKinematicViscosity);
    }
    return std::min(dt, maxDt);
}

} // namespace sph
