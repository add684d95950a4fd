#include "Density.h"

namespace sph {

void sumDensities(StepContext& ctx) {
    FluidParticles& f = ctx.fluid;
    const BoundaryParticles& bd = ctx.boundary;
    const float m = ctx.mass;
    ctx.kernels.visit([&](auto W, auto) {
        forEachOwned(ctx, [&](std::size_t i) { // the halo's come from their owners
            const Vec3 xi = f.x[i];
            float rho = 0.0f; // eq. (8), the particle itself included
            const std::uint32_t* nb = ctx.fluidNeighbors.data(i);
            for (std::uint32_t c = 0, e = ctx.fluidNeighbors.count(i); c < e; ++c)
                rho += W((xi - f.x[nb[c]]).squaredNorm());
            rho *= m;
            float rhoB = 0.0f; // boundary particles contribute psi_b W (Akinci et al. 2012)
            const std::uint32_t* bn = ctx.boundaryNeighbors.data(i);
            for (std::uint32_t c = 0, e = ctx.boundaryNeighbors.count(i); c < e; ++c)
                rhoB += bd.psi[bn[c]] * W((xi - bd.x[bn[c]]).squaredNorm());
            rho += rhoB;
            f.rho[i] = rho;
        });
    });
}

} // namespace sph
