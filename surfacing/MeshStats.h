#pragma once
/// @file MeshStats.h
/// Measurements of a TriangleMesh: enclosed volume, area, watertightness, and the distance
/// between two surfaces (what `sph_surface --compare` reports).

#include "TriangleMesh.h"

#include <cstddef>
#include <vector>

namespace sph::surfacing {

/// Edge topology of a mesh.
struct EdgeReport {
    std::size_t edges = 0;               ///< undirected edges
    std::size_t boundaryEdges = 0;       ///< used by one triangle only
    std::size_t nonManifoldEdges = 0;    ///< used by more than two triangles
    std::size_t misorientedEdges = 0;    ///< two triangles running the same way along the edge
    std::size_t degenerateTriangles = 0; ///< repeated vertex or zero area

    /// Every edge shared by exactly two triangles with opposite orientation, none degenerate.
    bool watertight() const {
        return boundaryEdges == 0 && nonManifoldEdges == 0 && misorientedEdges == 0 &&
               degenerateTriangles == 0;
    }
};

/// Classify every edge of @a mesh.
EdgeReport edgeReport(const TriangleMesh& mesh);

/// Signed enclosed volume (divergence theorem); positive when the triangles face outwards.
double enclosedVolume(const TriangleMesh& mesh);

/// Total triangle area.
double surfaceArea(const TriangleMesh& mesh);

/// Unit vertex normals: area-weighted sums of the adjacent triangles' normals.
std::vector<Vec3f> areaWeightedNormals(const TriangleMesh& mesh);

/// Distances from the vertices of one mesh to the surface of the other.
struct SurfaceDistance {
    double mean = 0.0; ///< over the vertices of both meshes (each to the other surface)
    double max = 0.0;  ///< symmetric Hausdorff distance, sampled at the vertices
};

/// Exact point-to-triangle distances, both ways, accelerated by a uniform grid of cell size
/// @a cellSize (use the voxel size). Both meshes empty gives 0; one empty gives infinity.
SurfaceDistance surfaceDistance(const TriangleMesh& a, const TriangleMesh& b, double cellSize);

} // namespace sph::surfacing
