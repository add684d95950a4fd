#pragma once
/// @file Density.h
/// The SPH density sum (seed eq. 8) with boundary particles (Akinci et al. 2012):
///   rho_i = m sum_j W(r_ij) (the particle itself included) + sum_b psi_b W(r_ib),
/// W the density kernel of ctx.kernels. A pressure solver calls it for what it needs.

#include "StepContext.h"

namespace sph {

/// Writes the sum into ctx.fluid.rho for the current positions and neighbour lists.
void sumDensities(StepContext& ctx);

} // namespace sph
