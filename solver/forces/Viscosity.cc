#include "Viscosity.h"

namespace sph {

void ViscosityMueller2003::addAccelerations(StepContext& ctx) const {
    FluidParticles& f = ctx.fluid;
    const Kernels& k = ctx.kernels;
    const float m = ctx.mass;
    forEachParticle(f.size(), [&](std::size_t i) {
        const Vec3 xi = f.x[i], vi = f.v[i];
        Vec3 sum = Vec3::Zero();
        const std::uint32_t* nb = ctx.fluidNeighbors.data(i);
        for (std::uint32_t c = 0, e = ctx.fluidNeighbors.count(i); c < e; ++c) {
            const std::uint32_t j = nb[c];
            const float r = (xi - f.x[j]).norm();
            sum += (f.v[j] - vi) * (m / f.rho[j] * k.viscosityLaplacian(r));
        }
        Vec3 acc = sum * (mMu / f.rho[i]);
        if (mBoundaryMu > 0.0f) {
            Vec3 wall = Vec3::Zero();
            const std::uint32_t* bn = ctx.boundaryNeighbors.data(i);
            for (std::uint32_t c = 0, e = ctx.boundaryNeighbors.count(i); c < e; ++c) {
                const std::uint32_t b = bn[c];
                const float r = (xi - ctx.boundary.x[b]).norm();
                wall -= vi * (ctx.boundary.psi[b] / f.rho[i] * k.viscosityLaplacian(r));
            }
            acc += wall * (mBoundaryMu / f.rho[i]);
        }
        f.a[i] += acc;
    });
}

void ArtificialViscosityMonaghan1992::addAccelerations(StepContext& ctx) const {
    FluidParticles& f = ctx.fluid;
    const Kernels& k = ctx.kernels;
    const float h = k.h(), eps = 0.01f * h * h;
    const float nuScale = 2.0f * mAlpha * h * mSpeedOfSound;
    const float m = ctx.mass;
    forEachParticle(f.size(), [&](std::size_t i) {
        const Vec3 xi = f.x[i], vi = f.v[i];
        const float rhoi = f.rho[i];
        Vec3 acc = Vec3::Zero();
        const std::uint32_t* nb = ctx.fluidNeighbors.data(i);
        for (std::uint32_t c = 0, e = ctx.fluidNeighbors.count(i); c < e; ++c) {
            const std::uint32_t j = nb[c];
            const Vec3 r = xi - f.x[j];
            const float vr = (vi - f.v[j]).dot(r);
            if (vr >= 0.0f) continue;
            const float r2 = r.squaredNorm();
            const float pij = -nuScale / (rhoi + f.rho[j]) * vr / (r2 + eps);
            acc -= r * (pij * k.spikyGradFactor(std::sqrt(r2)));
        }
        f.a[i] += acc * m;
    });
}

} // namespace sph
