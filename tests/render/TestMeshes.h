#pragma once
/// @file TestMeshes.h  Meshes for the render tests, built by hand and written through assimp the
/// way sph_surface writes them (binary PLY by default, or OBJ).

#include <render/Mesh.h>

#include <string>

namespace sph {
namespace render {
namespace test {

/// UV sphere of radius @a r around @a center, normals pointing out, triangles wound
/// counter-clockwise seen from outside.
Mesh makeSphere(const Eigen::Vector3f& center, float r, int segments = 96, int rings = 48);

/// Axis-aligned box with flat faces (4 vertices each, normals out).
Mesh makeBox(const Eigen::Vector3f& min, const Eigen::Vector3f& max);

/// One quad in the plane z = @a z, from (-h, -h) to (h, h), normal +z.
Mesh makeQuad(float h, float z);

/// Writes @a mesh with assimp: format "plyb" (binary PLY), "ply" (ASCII) or "obj".
void writeMesh(const std::string& path, const Mesh& mesh, const std::string& format = "plyb");

/// A fresh empty folder under the system temp folder, removed by the caller or left for
/// inspection; @a name makes it recognisable.
std::string makeTempFolder(const std::string& name);

} // namespace test
} // namespace render
} // namespace sph
