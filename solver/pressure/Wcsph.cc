#include "Wcsph.h"

#include "../TimeStep.h"

#include <algorithm>
#include <cmath>

namespace sph {

Wcsph::Wcsph(const Scene& scene)
    : mEos(scene.fluid), mGravity(scene.gravity), mSpeedOfSound(scene.fluid.speedOfSound),
      mArtificialViscosity(scene.fluid.artificialViscosity),
      mTimeStepScale(scene.time.timeStepScale),
      mKinematicViscosity(std::max(scene.fluid.viscosity, scene.fluid.boundaryViscosity) /
                          scene.fluid.restDensity) {}

void Wcsph::afterDensities(StepContext& ctx) {
    FluidParticles& f = ctx.fluid;
    mPressureTerm.resize(f.size());
    forEachParticle(f.size(), [&](std::size_t i) {
        const float rho = f.rho[i];
        f.p[i] = mEos.pressure(rho); // eqs. (9), (10)
        mPressureTerm[i] = f.p[i] / (rho * rho);
    });
}

void Wcsph::addAccelerations(StepContext& ctx) {
    // Pressure, eq. (11): a_i = -m sum_j (p_i / rho_i^2 + p_j / rho_j^2) grad W(r_ij), W the
    // gradient kernel (spiky by default),
    // with the artificial viscosity Pi_ij of Becker and Teschner 2007 (their eq. 6, after
    // Monaghan 1992) inside the same sum:
    //   Pi_ij = -nu min(v_ij . r_ij, 0) / (|r_ij|^2 + 0.01 h^2), nu = 2 alpha h c_s / (rho_i + rho_j),
    // and against boundary particles b (walls at rest, docs/physics.md "Boundaries") the same
    // sum with the wall's pressure extrapolated hydrostatically from particle i, the per-pair
    // form of Adami, Hu and Adams 2012 (eq. 27 with a resting wall), rho_b = rho_i, and the
    // artificial viscosity of the wall-normal velocity only (walls stay free-slip):
    //   a_i -= sum_b psi_b (p_i / rho_i^2 + p_b / rho_i^2 + Pi_ib) grad W_spiky(r_ib),
    //   p_b = p_i + rho_i g . (x_b - x_i), negative p_b treated as fluid.negativePressure says.
    FluidParticles& f = ctx.fluid;
    const BoundaryParticles& bd = ctx.boundary;
    const Kernels& k = ctx.kernels;
    const float m = ctx.mass;
    const float h = k.h(), eps = 0.01f * h * h;
    const float nuScale = 2.0f * mArtificialViscosity * h * mSpeedOfSound;
    const bool moving = ctx.boundaryMoves;
    k.visit([&](auto, auto gradFactor) {
        forEachParticle(f.size(), [&](std::size_t i) {
            const Vec3 xi = f.x[i], vi = f.v[i];
            const float pi = mPressureTerm[i], rhoi = f.rho[i];
            Vec3 acc = Vec3::Zero();
            const std::uint32_t* nb = ctx.fluidNeighbors.data(i);
            for (std::uint32_t c = 0, e = ctx.fluidNeighbors.count(i); c < e; ++c) {
                const std::uint32_t j = nb[c];
                const Vec3 r = xi - f.x[j];
                const float r2 = r.squaredNorm();
                const float approach = std::min((vi - f.v[j]).dot(r), 0.0f);
                const float visc = -nuScale * approach / ((rhoi + f.rho[j]) * (r2 + eps));
                acc -= r * ((pi + mPressureTerm[j] + visc) * gradFactor(std::sqrt(r2)));
            }
            acc *= m;
            const std::uint32_t* bn = ctx.boundaryNeighbors.data(i);
            const std::uint32_t nbCount = ctx.boundaryNeighbors.count(i);
            if (nbCount > 0) {
                // Wall normal at i: the direction in which the boundary's kernel weight falls off.
                Vec3 normal = Vec3::Zero();
                for (std::uint32_t c = 0; c < nbCount; ++c) {
                    const Vec3 r = xi - bd.x[bn[c]];
                    normal -= r * (bd.psi[bn[c]] * gradFactor(r.norm()));
                }
                const float n2 = normal.squaredNorm();
                const Vec3 vNormal = n2 > 0.0f ? Vec3(normal * (vi.dot(normal) / n2)) : Vec3::Zero();
                const float invRho = 1.0f / rhoi, nuWall = nuScale / (2.0f * rhoi);
                Vec3 wall = Vec3::Zero();
                for (std::uint32_t c = 0; c < nbCount; ++c) {
                    const std::uint32_t b = bn[c];
                    const Vec3 r = xi - bd.x[b];
                    const float r2 = r.squaredNorm();
                    float pb, approach;
                    if (moving) {
                        // A moving wall (Adami et al. 2012, eq. 27): the pressure extrapolated
                        // with g - a_b, the approach with the velocity relative to the wall.
                        const Vec3 vb = bd.v[b];
                        pb = mEos.limitNegative(pi - (mGravity - bd.a[b]).dot(r) * invRho);
                        approach = n2 > 0.0f ? (vi - vb).dot(normal) * normal.dot(r) / n2 : 0.0f;
                    } else {
                        pb = mEos.limitNegative(pi - mGravity.dot(r) * invRho);
                        approach = vNormal.dot(r);
                    }
                    const float visc = -nuWall * std::min(approach, 0.0f) / (r2 + eps);
                    wall -= r * (bd.psi[b] * (pi + pb + visc) * gradFactor(std::sqrt(r2)));
                }
                acc += wall;
            }
            f.a[i] += acc;
        });
    });
}

double Wcsph::timeStep(const StepContext& ctx, float maxAcceleration, double maxDt) const {
    return stableTimeStep(ctx.kernels.h(), mSpeedOfSound, maxAcceleration, mTimeStepScale, maxDt,
                          mKinematicViscosity);
}

} // namespace sph
