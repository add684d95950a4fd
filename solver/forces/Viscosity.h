#pragma once
/// @file Viscosity.h
/// Viscosity after Mueller et al. 2003, seed eq. (12), in its dimensionally consistent form
///   a_i = (mu / rho_i) sum_j m (v_j - v_i) / rho_j  lap W_visc(r_ij, h)
/// (the seed prints F = mu m^2 sum (v_j - v_i) / rho_j lap W, which drops 1 / rho_i).
/// Walls count as fluid at rest, with their own (optional) viscosity.
/// @see M. Mueller, D. Charypar, M. Gross, SCA 2003, eq. (14) and the viscosity kernel.

#include "Force.h"

namespace sph {

class ViscosityMueller2003 : public Force {
public:
    ViscosityMueller2003(float mu, float boundaryMu) : mMu(mu), mBoundaryMu(boundaryMu) {}
    std::string name() const override { return "viscosity/mueller2003"; }
    void addAccelerations(StepContext& ctx) const override;

private:
    float mMu, mBoundaryMu;
};

/// Artificial viscosity (Monaghan 1992), as Becker and Teschner 2007 use it with the Tait
/// equation (their eq. 10):
///   a_i = -m sum_j Pi_ij grad W_spiky(r_ij),  Pi_ij = -nu min(v_ij . r_ij, 0) / (|r_ij|^2 + 0.01 h^2),
///   nu = 2 alpha h c_s / (rho_i + rho_j).
/// It acts only between approaching particles and conserves linear and angular momentum.
/// @see M. Becker, M. Teschner, SCA 2007; J. J. Monaghan, Annu. Rev. Astron. Astrophys. 1992.
class ArtificialViscosityMonaghan1992 : public Force {
public:
    ArtificialViscosityMonaghan1992(float alpha, float speedOfSound)
        : mAlpha(alpha), mSpeedOfSound(speedOfSound) {}
    std::string name() const override { return "viscosity/monaghan1992"; }
    void addAccelerations(StepContext& ctx) const override;

private:
    float mAlpha, mSpeedOfSound;
};

} // namespace sph
