#include "Wcsph.h"

#include "../Density.h"
#include "../TimeStep.h"

#include <algorithm>
#include <cmath>

namespace sph {

Wcsph::Wcsph(const Scene& scene, FluidParticles& fluid)
    : mEos(scene.fluid), mGravity(scene.gravity), mSpeedOfSound(scene.fluid.speedOfSound),
      mArtificialViscosity(scene.fluid.artificialViscosity),
      mTimeStepScale(scene.time.timeStepScale),
      mKinematicViscosity(std::max(scene.fluid.viscosity, scene.fluid.boundaryViscosity) /
                          scene.fluid.restDensity),
      mContinuity(scene.fluid.densityEquation == DensityEquation::Continuity),
      mRho0(scene.fluid.restDensity),
      mDiffusion(scene.fluid.densityDiffusion * 0.5f * scene.supportRadius() *
                 scene.fluid.speedOfSound) {
    // Particles that enter (sources) start at rest density.
    if (mContinuity) mDensityField = fluid.carried.add("wcsph.density", mRho0);
}

void Wcsph::findDensities(StepContext& ctx) {
    FluidParticles& f = ctx.fluid;
    if (!mContinuity) {
        sumDensities(ctx);
    } else if (!mStarted) {
        // A new run starts the carried density from the sum where that is above rest density
        // (the hydrostatic start's compression) and at rest density where the kernel is cut
        // off (the free surface, the fluid's edges); later it is the carried value alone.
        sumDensities(ctx);
        std::vector<float>& rho = f.carried[mDensityField];
        forEachParticle(f.size(),
                        [&](std::size_t i) { rho[i] = f.rho[i] = std::max(f.rho[i], mRho0); });
        mStarted = true;
    } else {
        f.rho = f.carried[mDensityField];
    }
    refreshHalo(ctx, f.rho); // the pressure below, and every sum over neighbours, read it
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
        forEachOwned(ctx, [&](std::size_t i) {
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

void Wcsph::densityRates(StepContext& ctx) {
    // At the old positions and with the new velocities:
    // D rho_i / Dt = sum_j m v_ij . grad W_ij + sum_b psi_b (v_i - v_b) . grad W_ib + D_i with
    // the diffusion of Molteni and Colagrossi 2009 (delta h_s c_s, h_s = h / 2 the smoothing
    // length) between fluid particles, less the difference that hydrostatic pressure makes
    // (Fourtakas et al. 2019, linearised: rho^H_ji = rho0 g . (x_j - x_i) / c_s^2):
    //   D_i = -2 delta h_s c_s sum_j (m / rho_j) (rho_j - rho_i - rho^H_ji) (1/r) dW/dr.
    FluidParticles& f = ctx.fluid;
    const BoundaryParticles& bd = ctx.boundary;
    const float m = ctx.mass;
    const Vec3 gHydro = mGravity * (mRho0 / (mSpeedOfSound * mSpeedOfSound));
    mDensityRate.resize(f.size());
    ctx.kernels.visit([&](auto, auto gradFactor) {
        forEachOwned(ctx, [&](std::size_t i) {
            const Vec3 xi = f.x[i], vi = f.v[i];
            const float rhoi = f.rho[i];
            float flow = 0.0f, diffusion = 0.0f;
            const std::uint32_t* nb = ctx.fluidNeighbors.data(i);
            for (std::uint32_t c = 0, e = ctx.fluidNeighbors.count(i); c < e; ++c) {
                const std::uint32_t j = nb[c];
                const Vec3 r = xi - f.x[j];
                const float gf = gradFactor(r.norm());
                flow += (vi - f.v[j]).dot(r) * gf;
                const float jump = f.rho[j] - rhoi + gHydro.dot(r); // rho^H_ji = -gHydro . r
                diffusion += jump / f.rho[j] * gf;
            }
            float wall = 0.0f;
            const std::uint32_t* bn = ctx.boundaryNeighbors.data(i);
            for (std::uint32_t c = 0, e = ctx.boundaryNeighbors.count(i); c < e; ++c) {
                const std::uint32_t b = bn[c];
                const Vec3 r = xi - bd.x[b];
                wall += bd.psi[b] * (vi - bd.v[b]).dot(r) * gradFactor(r.norm());
            }
            mDensityRate[i] = m * flow + wall - 2.0f * mDiffusion * m * diffusion;
        });
    });
}

void Wcsph::advance(StepContext& ctx, double dt) {
    if (!mContinuity) return;
    // The rates of the velocities that move the particles this sub-step (v + dt a): with
    // the old ones density and positions drift apart and the column blows up in 0.05 s.
    densityRates(ctx);
    std::vector<float>& rho = ctx.fluid.carried[mDensityField];
    const float h = static_cast<float>(dt);
    forEachOwned(ctx, [&](std::size_t i) { rho[i] += h * mDensityRate[i]; });
}

double Wcsph::timeStep(const StepContext& ctx, float maxAcceleration, double maxDt) const {
    return stableTimeStep(ctx.kernels.h(), mSpeedOfSound, maxAcceleration, mTimeStepScale, maxDt,
                          mKinematicViscosity);
}

} // namespace sph
