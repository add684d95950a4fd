#pragma once
/// @file Collision.h
/// The obstacles' surface as a narrow-band level set (`collision`), built from the solids'
/// own signed distances (the question the solver asks them), so a mesh, box, sphere or
/// cylinder, still or carried by its motion, is written as the solver saw it.

#include <geometry/Solid.h>

#include <openvdb/openvdb.h>

#include <vector>

namespace sph::volume {

/// A level set (class GRID_LEVEL_SET, name `collision`, negative inside any of @a solids,
/// background halfWidth * voxelSize, the transform of `density`: voxel centres at
/// ijk * voxelSize) of the union of @a solids: every voxel within halfWidth voxels of the
/// surface active with its signed distance, inside tiles and voxels at -background.
/// Deterministic whatever the thread count. Null when @a solids is empty.
/// @throw RasterError if voxelSize or halfWidth is not finite and positive (halfWidth >= 1).
openvdb::FloatGrid::Ptr collisionLevelSet(const std::vector<geometry::SolidPtr>& solids,
                                          float voxelSize, float halfWidth = 3.0f);

} // namespace sph::volume
