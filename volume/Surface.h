#pragma once
/// @file Surface.h
/// The density iso surface as a narrow-band level set (`surface`), for renderers and DCC
/// tools that want a level set rather than a fog volume.

#include "volume/Errors.h"

#include <openvdb/openvdb.h>

namespace sph::volume {

/// Throws RasterError unless isoValue is finite and > 0, halfWidth is finite and >= 1 and
/// offset is finite.
void validateSurface(float isoValue, float halfWidth, float offset = 0.0f);

/// How the distances of the level set are computed.
enum class SurfaceMethod {
    /// Fast sweeping (openvdb::tools::fogToSdf: the Eikonal equation solved outwards from the
    /// voxels the iso surface passes through) on a band of voxels around those crossings,
    /// then cut to the narrow band. About 2.5x faster than MeshRebuild (docs/performance.md);
    /// first-order distances.
    FastSweeping,
    /// openvdb::tools::levelSetRebuild: mesh the iso surface (volumeToMesh), then exact
    /// distances to that mesh (meshToVolume). The previous method, kept for comparison.
    MeshRebuild,
    /// The distance to the tangent plane of the nearest iso crossing on a voxel edge (the
    /// crossing by linear interpolation, the normal from the density's gradient), with the
    /// sign of the voxel's own density (SurfaceCrossings.cc). The default: second-order
    /// distances, and 6 to 10x faster than FastSweeping (docs/performance.md).
    Crossings,
};

/// A narrow-band signed distance field (class GRID_LEVEL_SET, name `surface`, negative
/// inside, background halfWidth * voxel size, same transform as `density`) of the surface
/// density(x) = isoValue, where inside is density > isoValue, moved outwards by @a offset
/// (m, may be negative): its zero crossing lies at distance offset outside the iso surface.
/// @throw RasterError if isoValue is not in (0, inf), halfWidth < 1 or offset is not finite.
openvdb::FloatGrid::Ptr surfaceFromDensity(const openvdb::FloatGrid& density, float isoValue,
                                           float halfWidth = 3.0f,
                                           SurfaceMethod method = SurfaceMethod::Crossings,
                                           float offset = 0.0f);

} // namespace sph::volume
