#pragma once
/// @file PlyReader.h  A strict reader of PLY meshes (ASCII and binary, either byte order).
///
/// Assimp 5.2 (Debian 12) cannot be trusted with PLY: it loops forever on a header without
/// `end_header`, crashes on a short binary body, and drops 0x0A bytes of a valid binary body
/// that fall where its line reader looks (assimp issues #5341 and #5692, fixed upstream in
/// 2025), which scrambles the faces of some of the very files its exporter writes. Meshes in
/// .ply therefore come through this reader; other formats through assimp.

#include "TriangleMesh.h"

#include <cstdint>
#include <string>
#include <vector>

namespace sph::geometry {

/// Reads the vertices (x, y, z and, if present, nx, ny, nz) and faces (vertex_indices or
/// vertex_index lists; polygons are fanned into triangles, shorter lists dropped) of the PLY
/// file @a path; normals only when the file has all three. A file with no faces gives an empty
/// mesh.
/// @throw MeshFileError naming the file and what is wrong: not a PLY, a malformed header, a body
///        shorter than the header says, a face naming a missing vertex, a non-finite coordinate.
TriangleMesh readPly(const std::string& path);

/// The vertices of a PLY point cloud (faces, if any, ignored), with each vertex's `kind`
/// property where it has one (sph_whitewater's files: 0 spray, 1 foam, 2 bubble).
struct PointCloud {
    std::vector<Vec3> positions;
    std::vector<std::uint8_t> kinds; ///< one per position; 0 when the file has no `kind`
};

/// @throw MeshFileError as readPly().
PointCloud readPlyPoints(const std::string& path);

} // namespace sph::geometry
