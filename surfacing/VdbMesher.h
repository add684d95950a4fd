#pragma once
/// @file VdbMesher.h
/// The reference mesher: openvdb::tools::volumeToMesh, made to produce the same kind of mesh
/// as ours (triangles only, counter-clockwise seen from outside the fluid, unit vertex
/// normals). The only translation unit that includes VolumeToMesh.h.

#include "TriangleMesh.h"

#include <openvdb/openvdb.h>

namespace sph::surfacing {

/// Mesh the iso surface of @a grid with volumeToMesh (quads split along their 0-2 diagonal).
/// Normals are area-weighted averages of the adjacent triangles' normals.
/// @param adaptivity 0 (uniform, like marching cubes) to 1 (most simplified).
TriangleMesh vdbVolumeToMesh(const openvdb::FloatGrid& grid, float isoValue, double adaptivity);

} // namespace sph::surfacing
