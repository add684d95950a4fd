#pragma once
/// @file Kernels.h
/// The smoothing kernels of the seed model (section 2.3), after Mueller et al. 2003, and the
/// cohesion and adhesion splines of Akinci et al. 2013. All take the support radius h and
/// vanish for r > h. Functions of r take the distance; `...Grad` return dW/dr * (1 / r)
/// so that grad W(r_ij) = r_ij * gradFactor(r) without a square root or a division by r.
/// @see M. Mueller, D. Charypar, M. Gross, "Particle-based fluid simulation for interactive
///      applications", SCA 2003.
/// @see N. Akinci, G. Akinci, M. Teschner, "Versatile surface tension and adhesion for SPH
///      fluids", ACM TOG 32(6), 2013.

#include <cmath>

namespace sph {

inline constexpr float kPi = 3.14159265358979323846f;

/// Precomputed constants for a support radius h.
class Kernels {
public:
    explicit Kernels(float h)
        : mH(h), mH2(h * h),
          mPoly6(315.0f / (64.0f * kPi * std::pow(h, 9.0f))),
          mSpikyGrad(-45.0f / (kPi * std::pow(h, 6.0f))),
          mViscLap(45.0f / (kPi * std::pow(h, 6.0f))),
          mCohesion(32.0f / (kPi * std::pow(h, 9.0f))),
          mCohesionOffset(std::pow(h, 6.0f) / 64.0f),
          mAdhesion(0.007f / std::pow(h, 3.25f)) {}

    float h() const { return mH; }
    float h2() const { return mH2; }

    /// Eq. (6): W_poly6 = 315 / (64 pi h^9) (h^2 - r^2)^3, taking r^2.
    float poly6(float r2) const {
        if (r2 >= mH2) return 0.0f;
        const float d = mH2 - r2;
        return mPoly6 * d * d * d;
    }
    /// (1/r) dW_poly6/dr = -6 * 315 / (64 pi h^9) (h^2 - r^2)^2, taking r^2.
    float poly6GradFactor(float r2) const {
        if (r2 >= mH2) return 0.0f;
        const float d = mH2 - r2;
        return -6.0f * mPoly6 * d * d;
    }
    /// Eq. (7): W_spiky = 15 / (pi h^6) (h - r)^3.
    float spiky(float r) const {
        if (r >= mH) return 0.0f;
        const float d = mH - r;
        return (-mSpikyGrad / 3.0f) * d * d * d;
    }
    /// (1/r) dW_spiky/dr = -45 / (pi h^6) (h - r)^2 / r; 0 at r = 0 (no direction).
    float spikyGradFactor(float r) const {
        if (r >= mH || r <= 0.0f) return 0.0f;
        const float d = mH - r;
        return mSpikyGrad * d * d / r;
    }
    /// Laplacian of Mueller's viscosity kernel: 45 / (pi h^6) (h - r). Used in eq. (12).
    float viscosityLaplacian(float r) const {
        if (r >= mH) return 0.0f;
        return mViscLap * (mH - r);
    }
    /// Eq. (17): Akinci 2013 cohesion spline C(r).
    float cohesion(float r) const {
        if (r > mH || r <= 0.0f) return 0.0f;
        const float a = (mH - r) * (mH - r) * (mH - r) * r * r * r;
        if (2.0f * r > mH) return mCohesion * a;
        return mCohesion * (2.0f * a - mCohesionOffset);
    }
    /// Akinci 2013 adhesion spline A(r) = 0.007 / h^3.25 (-4 r^2 / h + 6 r - 2 h)^(1/4)
    /// for h/2 < r <= h.
    float adhesion(float r) const {
        if (r > mH || 2.0f * r <= mH) return 0.0f;
        const float q = -4.0f * r * r / mH + 6.0f * r - 2.0f * mH;
        return q > 0.0f ? mAdhesion * std::sqrt(std::sqrt(q)) : 0.0f;
    }

private:
    float mH, mH2, mPoly6, mSpikyGrad, mViscLap, mCohesion, mCohesionOffset, mAdhesion;
};

} // namespace sph
