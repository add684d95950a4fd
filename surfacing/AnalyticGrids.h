#pragma once
/// @file AnalyticGrids.h
/// Fog-density grids of analytic shapes, built like the solver's `density` frames: value 1
/// inside, a linear ramp to 0 across the surface (0.5 exactly on it), only voxels with a
/// non-zero value active. Used by the tests and the benchmark.

#include <openvdb/openvdb.h>

#include <functional>

namespace sph::surfacing::analytic {

/// Signed distance in world units, negative inside.
using SignedDistance = std::function<double(const openvdb::Vec3d&)>;

struct FogSettings {
    double voxelSize = 0.1;
    /// Half width of the ramp, in voxels: density = clamp(0.5 - d / (2 w), 0, 1).
    double rampHalfWidth = 2.0;
    /// If > 0, only voxels with |d| < bandHalfWidth voxels are active (a narrow band, so the
    /// band's inner edge makes a second, inner surface); otherwise the whole inside is active.
    double bandHalfWidth = 0.0;
};

/// Sample @a distance at the voxel centres of @a worldBox (world units), in parallel.
openvdb::FloatGrid::Ptr makeFogGrid(const SignedDistance& distance, const openvdb::BBoxd& worldBox,
                                    const FogSettings& settings);

/// Sphere of radius @a radius around @a centre.
openvdb::FloatGrid::Ptr makeFogSphere(const openvdb::Vec3d& centre, double radius,
                                      const FogSettings& settings);

/// Torus around the z axis through @a centre.
openvdb::FloatGrid::Ptr makeFogTorus(const openvdb::Vec3d& centre, double majorRadius,
                                     double minorRadius, const FogSettings& settings);

/// Two spheres of radius @a radius touching at @a centre, side by side along x.
openvdb::FloatGrid::Ptr makeFogTwoSpheres(const openvdb::Vec3d& centre, double radius,
                                          const FogSettings& settings);

} // namespace sph::surfacing::analytic
