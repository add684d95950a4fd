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
/// With `fluid.initialPressure` = hydrostatic, supported runs of fluid along gravity are then
/// compressed to hydrostatic equilibrium (see InitialPressure and compressedDepth).
/// Deterministic order (z, then y, then x index of the lattice cell).
std::vector<Vec3> sampleFluid(const Scene& scene);

/// Hydrostatic compression of a Tait fluid: the depth z below the free surface at which the
/// fluid above a unit area has the mass rho0 s (s = the depth on the uncompressed lattice).
/// With rho(z) = rho0 (1 + k z)^(1/gamma), k = rho0 g / B = gamma g / c_s^2, integrating
/// rho0 ds = rho dz gives z(s) = ((1 + k s (gamma + 1) / gamma)^(gamma / (gamma + 1)) - 1) / k.
/// `gravity` is |g| in m/s^2; z = s for |g| = 0.
double compressedDepth(double restDepth, double gravity, const FluidSettings& fluid);

/// Whether the lattice point @a x belongs to a fluid block of @a shape (its solid @a solid):
/// a box's [min, max) on every axis, so that blocks side by side share no point; inside the
/// solid for every other shape.
bool inBlock(const Shape& shape, const geometry::Solid& solid, const Vec3& x);

/// An upper bound on the number of fluid particles (sum over blocks), computed without
/// allocating, for memory estimates and validation before anything runs.
double estimateFluidParticles(const Scene& scene);

/// Number of boundary layers needed to cover the kernel support: ceil(h / d).
int boundaryLayers(const Scene& scene);

/// Boundary particle positions: boundaryLayers() layers outside each closed container wall and
/// inside the surface of each obstacle (or, with `boundary: "surface"`, sampleSurface()), a
/// moving one as the scene places it (its body frame, which its motion carries). Deterministic order: the container's, then each obstacle's.
/// With @a obstacleOf, also the index of each particle's obstacle (-1: the container).
std::vector<Vec3> sampleBoundary(const Scene& scene, std::vector<int>* obstacleOf = nullptr);

/// The normal of the wall surface each boundary particle of sampleBoundary() stands for
/// (@a obstacleOf its obstacles, -1 the container), pointing into the fluid's side: for a
/// container particle beyond exactly one face of the container, that face's inward normal;
/// zero beyond two or three (an edge or corner stands for several walls) and for every
/// obstacle's particle (its faces against the container would mix projected and whole
/// gradients, which measured noisier than either). A flat wall's kernel gradients, summed
/// over its lattice of particles, point along this normal only in the continuum; pressure
/// solvers use it to keep the lattice's cell-to-cell tangential part out of the wall's push
/// (docs/physics.md, "Free-slip walls").
std::vector<Vec3> boundaryNormals(const Scene& scene, const std::vector<Vec3>& boundary,
                                  const std::vector<int>& obstacleOf);

/// Boundary points that follow the surface of @a solid (after Akinci et al. 2012): each
/// triangle of solid.surfaceMesh(d) on a barycentric grid of at most d, put on the solid's own
/// surface (closest()), then @a layers layers (k + 1/2) d inside it along the normal (a point
/// must then lie at least d / 4 inside the solid, of a deeper layer d / 2), thinned so that no two are
/// closer than d / 2 (the first kept, layer by layer in the mesh's order: deterministic). The
/// fluid starts d / 2 outside the surface, so its first layer is a spacing from the first
/// sheet, as from a lattice wall; the two faces of a wall a spacing thick give one sheet in
/// its middle.
std::vector<Vec3> sampleSurface(const geometry::Solid& solid, float d, int layers = 1);

/// Akinci et al. 2012's volume of each boundary particle, V_b = 1 / sum_k W(x_b - x_k) over
/// all boundary particles k (itself included) with the poly6 kernel of support @a h.
std::vector<float> boundaryVolumes(const std::vector<Vec3>& boundary, float h);

/// The factor gamma on a surface-sampled boundary particle's psi = gamma rho0 V_b that gives
/// a fluid particle of the lattice beside a flat wall the rest density, as a lattice wall
/// does: @a layers sheets of the boundary, the first a spacing from the fluid's first layer
/// (where sampleSurface() puts them), the fluid's lattice on the other side, all with the
/// poly6 kernel of support @a h and the lattice mass for spacing @a d. On that flat wall
/// gamma rho0 V_b is the lattice mass m, so a thick wall acts as a lattice wall; where a thin
/// wall has fewer layers, V_b and so psi are larger (Akinci's compensation).
float surfaceBoundaryScale(float h, float d, int layers);

/// An upper bound on the number of boundary particles, computed without allocating.
double estimateBoundaryParticles(const Scene& scene);

} // namespace sph
