#pragma once
/// @file TriangleMesh.h  Indexed triangles: what the mesh readers give, what a mesh solid is
/// made of and what the renderer draws.

#include "Types.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace sph::geometry {

using Triangle = std::array<std::uint32_t, 3>;

/// Vertices in world units; normals one per vertex or none; triangles counter-clockwise seen
/// from outside where the mesh is oriented (nothing here assumes it is).
struct TriangleMesh {
    std::vector<Vec3> vertices;
    std::vector<Vec3> normals; ///< empty, or one per vertex (as the file gave them)
    std::vector<Triangle> triangles;

    bool empty() const { return triangles.empty(); }
};

/// The bounds of the vertices that some triangle uses.
Box bounds(const TriangleMesh& mesh);

/// The total area of the triangles.
double surfaceArea(const TriangleMesh& mesh);

/// The signed volume enclosed (divergence theorem, positive for a closed mesh whose
/// triangles wind counter-clockwise seen from outside).
double signedVolume(const TriangleMesh& mesh);

/// The edges of a mesh after welding vertices at the same position: how closed and how
/// consistently oriented it is.
struct MeshTopology {
    std::size_t edges = 0;         ///< distinct undirected edges
    std::size_t boundaryEdges = 0; ///< used by one triangle: a hole or an open seam
    std::size_t nonManifoldEdges = 0; ///< used by three or more triangles
    std::size_t flippedEdges = 0;  ///< used twice in the same direction (inconsistent winding)
    std::size_t degenerateTriangles = 0; ///< zero area or repeated vertices
    bool closed() const { return boundaryEdges == 0 && nonManifoldEdges == 0; }
    bool consistentlyOriented() const { return flippedEdges == 0; }
};

/// Counts the edges of @a mesh with vertices at the same position welded.
MeshTopology analyse(const TriangleMesh& mesh);

/// @a mesh with vertices at exactly the same position merged into one, keeping the first's
/// index order; triangles that become degenerate are dropped. Normals are dropped.
TriangleMesh welded(const TriangleMesh& mesh);

/// @a mesh with the triangles of every edge-connected piece wound consistently (a breadth-first
/// walk over the welded edges that flips a neighbour wound against its parent), then every piece
/// whose signed volume is negative turned inside out. Pieces that are not closed keep the
/// orientation their first triangle had, flipped along with the signed-volume rule.
/// @a flipped, if given, gets the number of triangles turned.
TriangleMesh oriented(const TriangleMesh& mesh, std::size_t* flipped = nullptr);

/// @a mesh with one unit normal per vertex for drawing: the area-weighted normal of the
/// triangles around a corner that meet it at less than @a creaseDegrees, so a box keeps its
/// edges and a sphere is smooth; a vertex on a crease is split into one per side. Degenerate
/// triangles are dropped.
TriangleMesh withCreaseNormals(const TriangleMesh& mesh, float creaseDegrees = 40.0f);

/// A sphere of @a radius about @a centre: an icosahedron subdivided @a levels times
/// (20 * 4^levels triangles), closed, counter-clockwise seen from outside.
TriangleMesh icosphere(int levels, const Vec3& centre = Vec3::Zero(), float radius = 1.0f);

} // namespace sph::geometry
