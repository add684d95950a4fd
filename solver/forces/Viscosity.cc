#include "Viscosity.h"

namespace sph {

void ViscosityMueller2003::addAccelerations(StepContext& ctx) const {
    FluidParticles& f = ctx.fluid;
    const Kernels& k = ctx.kernels;
    const float m = ctx.mass;
    forEachOwned(ctx, [&](std::size_t i) {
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
                // Relative to the wall's own velocity (zero unless its obstacle moves).
                wall -= (vi - ctx.boundary.v[b]) *
                        (ctx.boundary.psi[b] / f.rho[i] * k.viscosityLaplacian(r));
            }
            acc += wall * (mBoundaryMu / f.rho[i]);
        }
        f.a[i] += acc;
    });
}

} // namespace sph
