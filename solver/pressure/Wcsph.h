#pragma once
/// @file Wcsph.h
/// Weakly compressible SPH (seed section 2): pressure from the Tait equation of state
/// (eqs. 9, 10), the symmetric pressure force (eq. 11) with the artificial viscosity of
/// Becker and Teschner 2007, and the sub-step bound of the speed of sound (section 4.1.2).
/// The density is the seed's summation (eq. 8) or, with `fluid.densityEquation`
/// `continuity`, a carried field integrated from the continuity equation with delta-SPH
/// density diffusion and its hydrostatic correction.
/// @see M. Becker, M. Teschner, "Weakly compressible SPH for free surface flows", SCA 2007.
/// @see D. Molteni, A. Colagrossi, "A simple procedure to improve the pressure evaluation in
///      hydrodynamic context using the SPH", Comput. Phys. Commun. 180, 2009.
/// @see G. Fourtakas, J. M. Dominguez, R. Vacondio, B. D. Rogers, "Local uniform stencil
///      (LUST) boundary condition for arbitrary 3-D boundaries in parallel smoothed particle
///      hydrodynamics (SPH) models", Computers & Fluids 190, 2019 (the hydrostatic term).

#include "../EquationOfState.h"
#include "PressureSolver.h"

#include <vector>

namespace sph {

class Wcsph : public PressureSolver {
public:
    /// With the continuity equation, registers the field "wcsph.density" in @a fluid.
    Wcsph(const Scene& scene, FluidParticles& fluid);
    std::string name() const override { return "pressure/wcsph"; }
    void findDensities(StepContext& ctx) override;
    void addAccelerations(StepContext& ctx) override;
    void advance(StepContext& ctx, double dt) override;
    double timeStep(const StepContext& ctx, float maxAcceleration, double maxDt) const override;

private:
    TaitEquation mEos;
    Vec3 mGravity;
    float mSpeedOfSound, mArtificialViscosity, mTimeStepScale;
    double mKinematicViscosity; ///< the larger of the fluid's and the walls', m^2/s
    std::vector<float> mPressureTerm; ///< p_i / rho_i^2, recomputed with the densities
    bool mContinuity;
    float mRho0, mDiffusion;          ///< delta h_s c_s (0: none)
    std::size_t mDensityField = 0;    ///< the carried density (continuity)
    bool mStarted = false;            ///< the carried density has its initial values
    std::vector<float> mDensityRate;  ///< D rho / Dt of the sub-step (continuity)

    void densityRates(StepContext& ctx);
};

} // namespace sph
