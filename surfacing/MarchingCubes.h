#pragma once
/// @file MarchingCubes.h
/// Our marching cubes over the active voxels of a sparse float grid.

#include "TriangleMesh.h"

#include <openvdb/openvdb.h>

namespace sph::surfacing {

/// Settings of marchingCubes(); the defaults suit the solver's rho/rho0 `density` grid.
struct MarchingCubesSettings {
    /// Iso value. For a fog density rho/rho0 the default 0.5 sits on the free surface: next to
    /// a flat surface a symmetric kernel sees half of its support filled (docs/surfacing.md).
    float isoValue = 0.5f;
    /// Fog volumes (and any grid not tagged as a level set): inside is value > iso and every
    /// inactive voxel counts as 0, so the surface closes where the active region ends.
    /// Level sets: inside is value < iso and inactive voxels keep their stored value
    /// (+-background). Set from the grid's class by marchingCubes(grid, iso).
    bool levelSet = false;
};

/// Mesh the iso surface of @a grid with marching cubes, leaf by leaf in parallel (TBB).
///
/// Cells are the cubes between voxel centres; only cells with at least one inside corner are
/// visited, and they are found from the active leaves (no dense copy). Watertight: one vertex
/// per crossed grid edge, shared by the cells around it; ambiguous faces resolved by one rule
/// (McTables.h). Vertex normals: central differences of the grid at the edge's two ends
/// (seed eqs. 22-24), interpolated to the crossing, normalised, pointing out of the fluid.
/// The output is identical whatever the number of threads.
/// @throw SettingsError if the iso value is not finite (or <= 0 for a fog volume).
TriangleMesh marchingCubes(const openvdb::FloatGrid& grid, const MarchingCubesSettings& settings);

/// Settings from the grid's class (level set or not) with the given iso value.
MarchingCubesSettings settingsFor(const openvdb::FloatGrid& grid, float isoValue);

} // namespace sph::surfacing
