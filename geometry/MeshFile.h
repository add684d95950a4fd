#pragma once
/// @file MeshFile.h  Reading mesh files: PLY through our strict reader (PlyReader.h says why),
/// OBJ, STL, OFF and the rest through assimp.

#include "TriangleMesh.h"

#include <string>

namespace sph::geometry {

/// The triangles of the mesh file @a path, all its meshes concatenated, polygons triangulated
/// (points and lines dropped), normals as the file has them (assimp generates smooth ones where
/// an OBJ or STL has none). A file with no faces gives an empty mesh.
/// @throw MeshFileError naming the file: missing, unreadable, malformed, a non-finite vertex.
TriangleMesh readMeshFile(const std::string& path);

/// Whether @a path's extension is one readMeshFile takes: .ply, .obj, .stl, .off (any case).
bool isMeshFileName(const std::string& path);

} // namespace sph::geometry
