#include "SurfaceTension.h"

namespace sph {

void SurfaceTensionAkinci2013::prepare(StepContext& ctx) {
    FluidParticles& f = ctx.fluid;
    const Kernels& k = ctx.kernels;
    const float scale = k.h() * ctx.mass;
    forEachOwned(ctx, [&](std::size_t i) {
        const Vec3 xi = f.x[i];
        Vec3 n = Vec3::Zero();
        const std::uint32_t* nb = ctx.fluidNeighbors.data(i);
        for (std::uint32_t c = 0, e = ctx.fluidNeighbors.count(i); c < e; ++c) {
            const std::uint32_t j = nb[c];
            const Vec3 r = xi - f.x[j];
            n += r * (k.poly6GradFactor(r.squaredNorm()) / f.rho[j]);
        }
        f.n[i] = n * scale;
    });
    refreshHalo(ctx, f.n); // the neighbours' curvature term reads it
}

void SurfaceTensionAkinci2013::addAccelerations(StepContext& ctx) const {
    FluidParticles& f = ctx.fluid;
    const Kernels& k = ctx.kernels;
    const float m = ctx.mass, rho0 = ctx.restDensity, gamma = mGamma;
    forEachOwned(ctx, [&](std::size_t i) {
        const Vec3 xi = f.x[i], ni = f.n[i];
        const float rhoi = f.rho[i];
        Vec3 acc = Vec3::Zero();
        const std::uint32_t* nb = ctx.fluidNeighbors.data(i);
        for (std::uint32_t c = 0, e = ctx.fluidNeighbors.count(i); c < e; ++c) {
            const std::uint32_t j = nb[c];
            if (j == i) continue;
            const Vec3 r = xi - f.x[j];
            const float len = r.norm();
            const float kij = 2.0f * rho0 / (rhoi + f.rho[j]);
            Vec3 pair = -(ni - f.n[j]); // eq. (19) / (gamma m_i)
            if (len > 1e-9f) pair -= r * (m * k.cohesion(len) / len); // eq. (16) / (gamma m_i)
            acc += kij * pair;
        }
        f.a[i] += gamma * acc;
    });
}

void AdhesionAkinci2013::addAccelerations(StepContext& ctx) const {
    FluidParticles& f = ctx.fluid;
    const Kernels& k = ctx.kernels;
    const float beta = mBeta;
    forEachOwned(ctx, [&](std::size_t i) {
        const Vec3 xi = f.x[i];
        Vec3 acc = Vec3::Zero();
        const std::uint32_t* bn = ctx.boundaryNeighbors.data(i);
        for (std::uint32_t c = 0, e = ctx.boundaryNeighbors.count(i); c < e; ++c) {
            const std::uint32_t b = bn[c];
            const Vec3 r = xi - ctx.boundary.x[b];
            const float len = r.norm();
            if (len > 1e-9f) acc -= r * (ctx.boundary.psi[b] * k.adhesion(len) / len);
        }
        f.a[i] += beta * acc;
    });
}

} // namespace sph
