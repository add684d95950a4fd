#pragma once
/// @file Mesh.h  A triangle mesh with per-vertex normals, as the renderer draws it, and its loader.

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace sph {
namespace render {

/// Axis-aligned bounding box; empty until a point is added.
struct Bounds {
    Eigen::Vector3f min = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
    Eigen::Vector3f max = Eigen::Vector3f::Constant(-std::numeric_limits<float>::max());

    /// True until the first point or non-empty box is added.
    bool empty() const { return min.x() > max.x(); }
    /// Grows the box to contain @a p.
    void add(const Eigen::Vector3f& p) {
        min = min.cwiseMin(p);
        max = max.cwiseMax(p);
    }
    /// Grows the box to contain @a other (an empty @a other changes nothing).
    void add(const Bounds& other) {
        if (!other.empty()) {
            add(other.min);
            add(other.max);
        }
    }
    /// Centre of the box (undefined when empty).
    Eigen::Vector3f center() const { return 0.5f * (min + max); }
    /// Half the diagonal: the radius of a sphere around the box.
    float radius() const { return 0.5f * (max - min).norm(); }
};

/// Indexed triangles with one normal per vertex. Positions and normals are packed xyz.
struct Mesh {
    std::vector<float> positions;  ///< 3 floats per vertex
    std::vector<float> normals;    ///< 3 floats per vertex, unit length
    std::vector<uint32_t> indices; ///< 3 indices per triangle
    Bounds bounds;                 ///< bounds of the positions

    /// Number of vertices.
    size_t vertexCount() const { return positions.size() / 3; }
    /// Number of triangles.
    size_t triangleCount() const { return indices.size() / 3; }
};

/// Loads a mesh file through sph::geometry::readMeshFile (PLY by our strict reader, OBJ, STL,
/// OFF and the rest through assimp, all its meshes concatenated).
/// Faces are triangulated; normals are generated (smooth) where the file has none.
/// A file with no faces loads as an empty mesh.
/// @throw MeshError if the file is missing, unreadable, or holds non-finite coordinates.
Mesh loadMesh(const std::string& path);

/// Sets mesh.normals to area-weighted face normals at each vertex; with @a keepGiven, only
/// where the normal present is zero or not finite (the others are normalised). Vertices of no
/// face get +y.
void computeNormals(Mesh& mesh, bool keepGiven);

/// Computes the bounds of the positions of @a mesh into mesh.bounds.
void computeBounds(Mesh& mesh);

} // namespace render
} // namespace sph
