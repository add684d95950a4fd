#pragma once
/// @file Dfsph.h
/// Divergence-free SPH (Bender and Koschier 2015, 2017): two pressure solves per sub-step
/// instead of an equation of state, so the sub-step is bound by the flow speed (a CFL
/// condition), not by the speed of sound.
///
/// - The divergence solve (beginStep, at the positions of the last neighbour search and
///   before the non-pressure forces) makes the velocity field divergence-free where a
///   particle has a full neighbourhood: D rho / Dt = 0.
/// - The constant-density solve (advance, with the velocities after the non-pressure forces)
///   makes the density the new positions will have equal to rest density wherever the fluid
///   would be compressed.
///
/// Both solve the same symmetric operator for non-negative pressures (a free surface pulls
/// nothing): conjugate gradients on an active set, then Bender and Koschier's projected
/// Jacobi iteration, from a warm start of the previous sub-step's values (kept in the field
/// registry, so the sort permutes them and the restart state holds them). Boundary particles
/// (walls, obstacles) mirror the fluid's pressure with its hydrostatic difference (Adami et
/// al. 2012) where that is positive and push with none elsewhere; Akinci et al.'s
/// single-sided wall term seeds the lattice's odd-even pressure mode that lets a resting
/// pool fall (docs/physics.md, "DFSPH", says what was measured).
/// @see J. Bender, D. Koschier, "Divergence-free smoothed particle hydrodynamics", SCA 2015;
///      "Divergence-free SPH for incompressible and viscous fluids", IEEE TVCG 23(3), 2017.
/// @see N. Akinci et al., "Versatile rigid-fluid coupling for incompressible SPH", ACM TOG
///      31(4), 2012.
/// @see S. Adami, X. Y. Hu, N. A. Adams, "A generalized wall boundary condition for smoothed
///      particle hydrodynamics", J. Comput. Phys. 231, 2012.
/// @see M. Hintermueller, K. Ito, K. Kunisch, "The primal-dual active set strategy as a
///      semismooth Newton method", SIAM J. Optim. 13, 2002.

#include "PressureSolver.h"

#include <cstdint>
#include <vector>

namespace sph {

struct PressureSettings;
class Kernels;

/// The relaxation of the projected Jacobi iteration for @a kernels on a lattice of spacing
/// @a spacing: Bender and Koschier's 1/2 where that is stable, less where the kernel's
/// support holds so many neighbours that it is not. The iteration y += w r / D converges for
/// w < 2 D / lambda_max, and on a lattice the operator's plane waves y = e^{i k.x} are its
/// eigenvectors with eigenvalue |S(k)|^2, S(k) = sum_j sin(k . r_j) V grad W(r_j), against
/// the diagonal D = sum_j |V grad W(r_j)|^2 (the sum of the gradients is 0 inside). The
/// largest |S|^2 / D over the Brillouin zone is 2.8 for the cubic spline at a support of 2 d
/// (so 1/2 is stable), 4.4 at 2.5 d and 7.5 at 3 d (where 1/2 diverges); returned is
/// min(1/2, 0.8 x 2 D / max |S|^2), the 0.8 a margin for disordered particles.
float jacobiRelaxation(const Kernels& kernels, float spacing);

class Dfsph : public PressureSolver {
public:
    /// Registers "dfsph.pressure" (pi = p rho0 / rho^2 of the last constant-density solve,
    /// m^2/s^2) and "dfsph.divergence" (the last divergence solve's potential, m^2/s).
    Dfsph(const Scene& scene, FluidParticles& fluid);
    std::string name() const override { return "pressure/dfsph"; }
    void findDensities(StepContext& ctx) override;
    void beginStep(StepContext& ctx) override;
    void addAccelerations(StepContext&) override {}
    void advance(StepContext& ctx, double dt) override;
    /// With the position correction: the velocities of the velocity solve.
    void endMove(StepContext& ctx) override;
    double timeStep(const StepContext& ctx, float maxAcceleration, double maxDt) const override;
    /// Its solves run over the halo too (their values are refreshed, their moves and the
    /// walls' push of the halo computed here).
    bool needsHaloNeighbours() const override { return true; }
    /// The position form is not, yet (docs/parallel.md, "Not yet").
    std::string notDistributable() const override;
    SolverCounters counters() const override { return mCounters; }

private:
    float mRho0, mSpacing, mCfl, mMaxDensityError, mMaxDivergenceError;
    int mMinIterations, mMaxIterations, mMaxDivergenceIterations; ///< 0: no divergence solve
    bool mPositionCorrection; ///< pressure.densityCorrection "position"
    double mMaxDt;            ///< time.maxTimeStep, s
    Vec3 mGravity;
    double mKinematicViscosity;
    float mDiagonalScale = 1; ///< mDiagonal of a particle inside the initial lattice
    float mRelaxation = 0.5f; ///< of the projected Jacobi iteration (jacobiRelaxation)
    std::size_t mPressureField = 0, mDivergenceField = 0;
    SolverCounters mCounters;

    // Of the last neighbour search (findDensities), in its particle order:
    std::vector<std::size_t> mFluidBegin, mBoundaryBegin; ///< offsets into the pair arrays
    /// V (1/r) dW/dr per fluid pair: V grad W_ij = (x_i - x_j) times it (recomputing x_i - x_j
    /// streams a third of the memory of stored gradients)
    std::vector<float> mFluidFactor;
    /// k_b (psi_b / rho0) grad W(x_i - x_b) per boundary pair, k_b = 2 where the wall
    /// mirrors the particle's pressure, else 1
    std::vector<Vec3> mBoundaryGrad;
    std::vector<Vec3> mWallPush;     ///< sum over i's boundary pairs of mBoundaryGrad
    std::vector<Vec3> mWallHydro;    ///< the mirrored walls' hydrostatic acceleration, m/s^2
    std::vector<float> mDiagonal;    ///< |sum_j G_ij + mWallPush_i|^2 + sum_j |G_ij|^2, G = V grad W
    std::vector<std::uint8_t> mFull; ///< a full neighbourhood (the divergence error counts)
    // Scratch of the solves:
    std::vector<float> mSource, mResidual, mError, mDot, mValue, mDirection, mPreconditioned,
        mProduct;
    std::vector<std::uint8_t> mActive;
    std::vector<Vec3> mMove;          ///< the moves of mValue
    std::vector<Vec3> mDirectionMove; ///< the moves of the conjugate gradients' direction
    /// Position correction: the velocity the particles moved with beyond what they keep
    std::vector<Vec3> mCorrection;
    std::vector<float> mRate; ///< position correction: dt D rho~ / Dt before the solves

    /// D rho~_i / Dt (rho~ = rho / rho0) of the current velocities into mSource.
    void densityRates(const StepContext& ctx);
    /// Solves for mValue >= 0 such that mSource_i + (A mValue)_i <= 0 with equality where
    /// mValue_i > 0; mMove is then the moves of mValue. @a tolerance bounds the mean
    /// compression left over the particles that count (all, or those with full
    /// neighbourhoods), averaged over all. Counts the solve into @a solves, its iterations
    /// into @a iterations, and into mCounters.unconverged when it stops short of tolerance.
    void solve(const StepContext& ctx, float tolerance, int minIterations, int maxIterations,
               bool fullOnly, std::uint64_t& solves, std::uint64_t& iterations);
    /// @a out = the moves of values @a y.
    void moves(const StepContext& ctx, std::vector<float>& y, std::vector<Vec3>& out);
    /// @a out = A y, and @a move the moves of y.
    void apply(const StepContext& ctx, std::vector<float>& y, std::vector<float>& out,
               std::vector<Vec3>& move);
    /// mResidual = mSource + A mValue, mMove the moves of mValue.
    void residual(const StepContext& ctx);
    /// The mean of max(mResidual, 0) over the particles that count, divided by all.
    double compressionError(const StepContext& ctx, bool fullOnly);
    /// The sub-step of the CFL condition: the largest displacement in it is mCfl spacings.
    double cflStep(const StepContext& ctx, float maxAcceleration) const;
};

} // namespace sph
