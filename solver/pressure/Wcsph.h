#pragma once
/// @file Wcsph.h
/// Weakly compressible SPH (seed section 2): pressure from the Tait equation of state
/// (eqs. 9, 10), the symmetric pressure force (eq. 11) with the artificial viscosity of
/// Becker and Teschner 2007, and the sub-step bound of the speed of sound (section 4.1.2).
/// @see M. Becker, M. Teschner, "Weakly compressible SPH for free surface flows", SCA 2007.

#include "../EquationOfState.h"
#include "PressureSolver.h"

#include <vector>

namespace sph {

class Wcsph : public PressureSolver {
public:
    explicit Wcsph(const Scene& scene);
    std::string name() const override { return "pressure/wcsph"; }
    void afterDensities(StepContext& ctx) override;
    void addAccelerations(StepContext& ctx) override;
    double timeStep(const StepContext& ctx, float maxAcceleration, double maxDt) const override;

private:
    TaitEquation mEos;
    Vec3 mGravity;
    float mSpeedOfSound, mArtificialViscosity, mTimeStepScale;
    double mKinematicViscosity; ///< the larger of the fluid's and the walls', m^2/s
    std::vector<float> mPressureTerm; ///< p_i / rho_i^2, recomputed with the densities
};

} // namespace sph
