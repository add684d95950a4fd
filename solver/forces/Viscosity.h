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

} // namespace sph
