#pragma once
/// @file Kernels.h
/// The smoothing kernels of the solver: the seed model's pair (section 2.3, after
/// Mueller et al. 2003: poly6 for densities, spiky for pressure gradients), the cubic spline
/// and the Wendland C2 kernel (one kernel for both), and the cohesion and adhesion splines of
/// Akinci et al. 2013. All take the support radius h and vanish for r >= h; all but Akinci's
/// splines are the shapes and normalisations of geometry/KernelShapes.h (the rasteriser's
/// too), in float with constants for one h. Functions of r
/// take the distance; `...GradFactor` return dW/dr * (1 / r) so that
/// grad W(r_ij) = r_ij * gradFactor(r) without a division by r. The scene's `kernel.type`
/// picks what density() and gradFactor() are.
/// @see J. J. Monaghan, "Smoothed particle hydrodynamics", Rep. Prog. Phys. 68, 2005 (the
///      cubic spline, here with support h: q = r / h, M4 with smoothing length h / 2).
/// @see H. Wendland, "Piecewise polynomial, positive definite and compactly supported radial
///      functions of minimal degree", Adv. Comput. Math. 4, 1995 (C2 in 3D:
///      (1 - q)^4 (1 + 4 q)); normalised as in Dehnen and Aly, MNRAS 425, 2012.
/// @see M. Mueller, D. Charypar, M. Gross, "Particle-based fluid simulation for interactive
///      applications", SCA 2003.
/// @see N. Akinci, G. Akinci, M. Teschner, "Versatile surface tension and adhesion for SPH
///      fluids", ACM TOG 32(6), 2013.

#include "geometry/KernelShapes.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace sph {

inline constexpr float kPi = 3.14159265358979323846f;

/// What density() and gradFactor() use (strings in the scene file).
enum class KernelType {
    Mueller2003, ///< poly6 for densities, spiky for gradients (the seed's pair)
    CubicSpline, ///< the M4 cubic spline for both
    WendlandC2,  ///< the Wendland C2 kernel for both
};

/// The scene file's name of @a type.
inline const char* kernelName(KernelType type) {
    switch (type) {
    case KernelType::Mueller2003: return "mueller2003";
    case KernelType::CubicSpline: return "cubicSpline";
    case KernelType::WendlandC2: return "wendlandC2";
    }
    return "?";
}

/// The type whose scene-file name is @a name into @a type; false (and @a type unchanged) for
/// a name that is none.
inline bool kernelNamed(const std::string& name, KernelType& type) {
    for (KernelType t : {KernelType::Mueller2003, KernelType::CubicSpline, KernelType::WendlandC2})
        if (name == kernelName(t)) {
            type = t;
            return true;
        }
    return false;
}

/// Precomputed constants for a support radius h.
class Kernels {
public:
    explicit Kernels(float h, KernelType type = KernelType::Mueller2003)
        : mType(type), mH(h), mH2(h * h), mInvH(1.0f / h),
          mCubic(float(kernel::kCubicNorm / std::pow(double(h), 3.0))),
          mWendland(float(kernel::kWendlandNorm / std::pow(double(h), 3.0))),
          mPoly6(float(kernel::kPoly6Norm / std::pow(double(h), 9.0))),
          mSpiky(float(kernel::kSpikyNorm / std::pow(double(h), 6.0))),
          mViscLap(float(kernel::kViscosityLaplacianNorm / std::pow(double(h), 6.0))),
          mCohesion(32.0f / (kPi * std::pow(h, 9.0f))), mCohesionOffset(std::pow(h, 6.0f) / 64.0f),
          mAdhesion(0.007f / std::pow(h, 3.25f)) {}

    float h() const { return mH; }
    float h2() const { return mH2; }
    KernelType type() const { return mType; }

    /// The kernel W of densities (eq. 8), taking r^2: poly6, the cubic spline or Wendland C2.
    /// One call; loops over neighbours use visit().
    float density(float r2) const {
        float w = 0.0f;
        visit([&](auto W, auto) { w = W(r2); });
        return w;
    }
    /// (1/r) dW/dr of gradients (pressure, eq. 11): spiky, the cubic spline or Wendland C2.
    float gradFactor(float r) const {
        float g = 0.0f;
        visit([&](auto, auto G) { g = G(r); });
        return g;
    }

    /// Calls f(W, gradFactor) with the density kernel of r^2 and the gradient factor of r
    /// of this type as callables of their own type, so that a loop over neighbours is
    /// compiled once per kernel with no switch inside (and the seed's pair exactly as it was).
    template <typename F> void visit(F&& f) const {
        switch (mType) {
        case KernelType::Mueller2003:
            f([this](float r2) { return poly6(r2); }, [this](float r) { return spikyGradFactor(r); });
            return;
        case KernelType::CubicSpline:
            f([this](float r2) { return cubic(std::sqrt(r2)); },
              [this](float r) { return cubicGradFactor(r); });
            return;
        case KernelType::WendlandC2:
            f([this](float r2) { return wendland(std::sqrt(r2)); },
              [this](float r) { return wendlandGradFactor(r); });
            return;
        }
    }

    /// Cubic spline: 8 / (pi h^3) (6 q^3 - 6 q^2 + 1) for q <= 1/2, 16 / (pi h^3) (1 - q)^3
    /// up to q = 1.
    /// (Both pieces are computed and one is chosen: neighbours come at random distances, and
    /// a branch on q would be mispredicted for about one pair in eight.)
    float cubic(float r) const {
        const float q = r * mInvH;
        const float d = std::max(1.0f - q, 0.0f); // 0 from q = 1 on
        const float inner = mCubic * kernel::cubicInner(q);
        const float outer = mCubic * kernel::cubicOuter(d);
        return q <= 0.5f ? inner : outer;
    }
    /// (1/r) dW/dr of the cubic spline: 8 / (pi h^3) (18 q - 12) / h^2 for q <= 1/2,
    /// -48 / (pi h^3) (1 - q)^2 / (q h^2) up to q = 1; finite at r = 0.
    float cubicGradFactor(float r) const {
        const float q = r * mInvH;
        const float s = mCubic * mInvH * mInvH;
        const float d = std::max(1.0f - q, 0.0f);
        const float inner = s * kernel::cubicInnerGrad(q);
        const float outer =
            s * kernel::cubicOuterGrad(d, std::max(q, 0.5f));  // q > 0.5 where it counts
        return q <= 0.5f ? inner : (q >= 1.0f ? 0.0f : outer); // +0 beyond, NaN stays NaN
    }
    /// Wendland C2: 21 / (2 pi h^3) (1 - q)^4 (1 + 4 q).
    float wendland(float r) const {
        const float q = r * mInvH;
        if (q >= 1.0f) return 0.0f;
        return mWendland * kernel::wendlandShape(q, 1.0f - q);
    }
    /// (1/r) dW/dr of Wendland C2: -20 * 21 / (2 pi h^5) (1 - q)^3; finite at r = 0.
    float wendlandGradFactor(float r) const {
        const float q = r * mInvH;
        if (q >= 1.0f) return 0.0f;
        return mWendland * mInvH * mInvH * kernel::wendlandGrad(1.0f - q);
    }

    /// Eq. (6): W_poly6 = 315 / (64 pi h^9) (h^2 - r^2)^3, taking r^2.
    float poly6(float r2) const {
        if (r2 >= mH2) return 0.0f;
        return mPoly6 * kernel::poly6Shape(mH2 - r2);
    }
    /// (1/r) dW_poly6/dr = -6 * 315 / (64 pi h^9) (h^2 - r^2)^2, taking r^2.
    float poly6GradFactor(float r2) const {
        if (r2 >= mH2) return 0.0f;
        return mPoly6 * kernel::poly6Grad(mH2 - r2);
    }
    /// Eq. (7): W_spiky = 15 / (pi h^6) (h - r)^3.
    float spiky(float r) const {
        if (r >= mH) return 0.0f;
        return mSpiky * kernel::spikyShape(mH - r);
    }
    /// (1/r) dW_spiky/dr = -45 / (pi h^6) (h - r)^2 / r; 0 at r = 0 (no direction).
    float spikyGradFactor(float r) const {
        if (r >= mH || r <= 0.0f) return 0.0f;
        return mSpiky * kernel::spikyGrad(mH - r, r);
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
    KernelType mType;
    float mH, mH2, mInvH, mCubic, mWendland, mPoly6, mSpiky, mViscLap, mCohesion, mCohesionOffset,
        mAdhesion;
};

} // namespace sph
