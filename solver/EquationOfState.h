#pragma once
/// @file EquationOfState.h
/// The Tait equation of state (seed eqs. 9 and 10), after Becker and Teschner 2007:
///   p = B ((rho / rho0)^gamma - 1),  B = rho0 c_s^2 / gamma.
/// @see M. Becker, M. Teschner, "Weakly compressible SPH for free surface flows", SCA 2007.

#include "Scene.h"

#include <cmath>

namespace sph {

class TaitEquation {
public:
    explicit TaitEquation(const FluidSettings& s)
        : mRho0(s.restDensity), mGamma(s.taitGamma),
          mB(s.restDensity * s.speedOfSound * s.speedOfSound / s.taitGamma),
          mMode(s.negativePressure), mNegScale(s.negativePressureScale) {}

    float stiffness() const { return mB; }

    float pressure(float rho) const {
        const float ratio = rho / mRho0;
        // gamma = 7 (the default) by repeated squaring: exact enough and much faster than pow.
        const float powered = mGamma == 7.0f ? ratio * ratio * ratio * ratio * ratio * ratio * ratio
                                             : std::pow(ratio, mGamma);
        return limitNegative(mB * (powered - 1.0f));
    }

    /// The scene's treatment of negative pressure (fluid.negativePressure) applied to p; also
    /// used for the pressure extrapolated to walls.
    float limitNegative(float p) const {
        if (p >= 0.0f) return p;
        switch (mMode) {
        case NegativePressure::Clamp: return 0.0f;
        case NegativePressure::Scale: return p * mNegScale;
        case NegativePressure::Allow: return p;
        }
        return p;
    }

private:
    float mRho0, mGamma, mB;
    NegativePressure mMode;
    float mNegScale;
};

} // namespace sph
