#pragma once
/// @file SurfaceTension.h
/// Surface tension after Akinci, Akinci and Teschner 2013 (seed section 2.5):
///   cohesion  (16)  F_coh(i<-j)  = -gamma m_i m_j C(|r_ij|) r_ij / |r_ij|
///   normal    (18)  n_i          =  h sum_j m_j / rho_j grad W(r_ij)
///   curvature (19)  F_curv(i<-j) = -gamma m_i (n_i - n_j)
///   total     (20, 21) F_st(i<-j) = K_ij (F_coh + F_curv), K_ij = 2 rho0 / (rho_i + rho_j)
/// The normal uses the poly6 gradient (the density kernel) and the paper's sign: it points
/// into the fluid, and with it the curvature term rounds a cube into a sphere (TestPhysics).
/// @see N. Akinci, G. Akinci, M. Teschner, ACM TOG 32(6) 182, 2013, eqs. (1) to (5).

#include "Force.h"

namespace sph {

class SurfaceTensionAkinci2013 : public Force {
public:
    explicit SurfaceTensionAkinci2013(float gamma) : mGamma(gamma) {}
    std::string name() const override { return "surfaceTension/akinci2013"; }
    void prepare(StepContext& ctx) override;
    void addAccelerations(StepContext& ctx) const override;

private:
    float mGamma;
};

/// Adhesion of the fluid to walls and obstacles (Akinci 2013, eq. 6):
///   F_adh(i<-b) = -beta m_i psi_b A(|r_ib|) r_ib / |r_ib|.
class AdhesionAkinci2013 : public Force {
public:
    explicit AdhesionAkinci2013(float beta) : mBeta(beta) {}
    std::string name() const override { return "adhesion/akinci2013"; }
    void addAccelerations(StepContext& ctx) const override;

private:
    float mBeta;
};

} // namespace sph
