#pragma once
/// @file SurfaceCrossings.h
/// Internal to volume/: the level set of SurfaceMethod::Crossings (Surface.h).

#include <openvdb/openvdb.h>

namespace sph::volume {

/// Signed distances (negative where density > isoValue) to the tangent planes of the
/// density's iso crossings, computed on every voxel within @a sweepWidth voxels of the
/// surface, moved out by @a offset (m) and cut to @a halfWidth voxels; background
/// halfWidth * voxel size, the interior's tiles flood-filled negative. Validation is the
/// caller's (surfaceFromDensity).
openvdb::FloatGrid::Ptr crossingsSurface(const openvdb::FloatGrid& density, float isoValue,
                                         float sweepWidth, float halfWidth, float offset);

} // namespace sph::volume
