#pragma once
/// @file Points.h
/// The particles themselves as an OpenVDB points grid (`points`), for DCC tools that
/// instance or re-mesh particles.

#include "volume/Errors.h"
#include "volume/ParticleView.h"

#include <openvdb/openvdb.h>
#include <openvdb/points/PointDataGrid.h>

#include <cstdint>
#include <string>
#include <vector>

namespace sph::volume {

/// A PointDataGrid named `points` holding every particle: position `P` (world space, m,
/// full float precision), and, when the view has them, `v` (Vec3f, m/s) and `density`
/// (float, kg/m^3); `id` (int32) is the view's id, or the particle index when ids are null.
/// `cellSize` is the grid's voxel size (m): points are bucketed into voxels of that size.
/// @throw RasterError if cellSize is not finite and > 0, or a position is not finite.
openvdb::points::PointDataGrid::Ptr pointsFromParticles(const ParticleView& view, float cellSize);

/// The particles of a points file (WriteOptions::pointsPath), in the order of their ids.
struct PointsFile {
    std::vector<float> positions;    ///< 3 per particle, m
    std::vector<float> velocities;   ///< 3 per particle, m/s (empty without `v`)
    std::vector<std::uint32_t> ids;
    /// The file's metadata where present (0 otherwise): simulated time (s), frames per
    /// second, kernel support h and particle spacing (m).
    double time = 0.0, fps = 0.0;
    float supportRadius = 0.0f, particleSpacing = 0.0f;
    ParticleView view() const;
};

/// Reads the `points` grid of @a path.
/// @throw IoError naming @a path when it cannot be opened, is not a VDB file, has no
///        PointDataGrid named `points`, or holds a position that is not finite.
PointsFile readPointsFile(const std::string& path);

} // namespace sph::volume
