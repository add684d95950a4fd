#pragma once
/// @file MeshIO.h
/// Mesh files through assimp, written atomically (a temporary name in the same directory,
/// then a rename), so a mesh file is either whole or absent.

#include "TriangleMesh.h"

#include <string>

namespace sph::surfacing {

/// Binary little-endian PLY (default: compact, exact floats, normals as nx ny nz; Blender,
/// MeshLab, ParaView and Houdini read it) or Wavefront OBJ (text, no .mtl file).
enum class MeshFormat { Ply, Obj };

/// "ply" or "obj" (case-sensitive). @throw SettingsError otherwise.
MeshFormat parseMeshFormat(const std::string& name);

/// File extension with the dot: ".ply" or ".obj".
std::string extension(MeshFormat format);

/// Write @a mesh (points, per-vertex normals, triangles) to @a path.
/// @throw MeshWriteError naming @a path; nothing is left at @a path or beside it.
void writeMesh(const TriangleMesh& mesh, const std::string& path, MeshFormat format);

} // namespace sph::surfacing
