#pragma once
/// @file Sampling.h
/// Initial particle placement: fluid blocks on a cubic lattice, walls and obstacles as
/// layers of boundary particles on the same lattice (see docs/physics.md, "Boundaries").

#include "Scene.h"

#include <cstddef>
#include <vector>

namespace sph {

/// Fluid particle positions: the union of the scene's fluid blocks sampled on the lattice
/// x = container.min + (i + 1/2) d, inside the container and outside the obstacles.
/// Deterministic order (z, then y, then x index).
std::vector<Vec3> sampleFluid(const Scene& scene);

/// An upper bound on the number of fluid particles (sum over blocks), computed without
/// allocating, for memory estimates and validation before anything runs.
double estimateFluidParticles(const Scene& scene);

/// Number of boundary layers needed to cover the kernel support: ceil(h / d).
int boundaryLayers(const Scene& scene);

/// Boundary particle positions: boundaryLayers() layers outside each container wall and
/// inside the surface of each obstacle. Deterministic order.
std::vector<Vec3> sampleBoundary(const Scene& scene);

/// An upper bound on the number of boundary particles, computed without allocating.
double estimateBoundaryParticles(const Scene& scene);

} // namespace sph
