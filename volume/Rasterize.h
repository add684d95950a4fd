#pragma once
/// @file Rasterize.h
/// Particles -> sparse OpenVDB grids: the SPH density field `density` (a fog volume holding
/// rho(x) / rho0) and the Shepard-normalised SPH velocity `vel`, built leaf by leaf straight
/// into the tree (no dense array), in parallel and bit-identical for any thread count.

#include "volume/Errors.h"
#include "volume/ParticleView.h"

#include <openvdb/openvdb.h>

#include <string>

namespace sph::volume {

/// The grids rasterised from one set of particles. `vel` is null when the view has no
/// velocities. Both share one transform and exactly the same active voxels.
struct RasterGrids {
    openvdb::FloatGrid::Ptr density;
    openvdb::Vec3fGrid::Ptr vel;
};

/// The leaves of @a grids as bytes (each leaf's origin, active mask and all 512 values), to
/// send to another process.
std::string packLeaves(const RasterGrids& grids);
/// Adds the leaves that packLeaves() made from another share of the same frame to @a grids
/// (the shares' leaves are disjoint). @throw RasterError for bytes that are not such grids.
void mergeLeaves(RasterGrids& grids, const std::string& packed);

/// Calls openvdb::initialize() once per process (thread-safe); every entry point of this
/// library calls it, so callers need not.
void initializeOpenVdb();

/// Throws RasterError naming the first bad field (voxelSize, supportRadius, particleMass,
/// restDensity must be finite and > 0; the kernel must span fewer than 4096 voxels).
void validate(const RasterSettings& settings);

/// Rasterises the particles.
///
/// `density` (class GRID_FOG_VOLUME, background 0): at every voxel centre x = ijk * voxelSize,
/// rho(x) / rho0 = sum_j m W_poly6(|x - x_j|, h) / rho0, W_poly6(r, h) =
/// 315 / (64 pi h^9) (h^2 - r^2)^3 for r < h. A voxel is active exactly when its value is
/// > 0, i.e. its centre lies within h of at least one particle.
///
/// `vel` (vector type VEC_CONTRAVARIANT_RELATIVE, m/s), only when `view.velocities` is set:
/// sum_j (m / rho_j) v_j W / sum_j (m / rho_j) W with rho_j from `view.densities`, or rho0
/// when that is null.
///
/// @throw RasterError on bad settings, null arrays, non-finite positions or velocities,
///        non-positive densities, or positions too far from the origin for the voxel size.
RasterGrids rasterize(const ParticleView& view, const RasterSettings& settings);

/// Only the `density` grid (ignores velocities).
openvdb::FloatGrid::Ptr rasterizeDensity(const ParticleView& view, const RasterSettings& settings);

} // namespace sph::volume
