#pragma once
/// @file MeshSolid.h  A triangle mesh as a solid, robust to the meshes users have: open seams,
/// duplicated vertices, inverted or mixed face orientation, self-intersections.
///
/// Inside is decided by the generalised winding number (Jacobson, Kavan and Sorkine-Hornung
/// 2013): the solid angle the triangles subtend at the point over 4 pi, 1 inside a closed
/// outward mesh, 0 outside, and a smooth value in between across holes; a point is inside when
/// it is at least 1/2. Far clusters of triangles are summed by their multipole expansion to second
/// order (Barill et al. 2018, "Fast winding numbers for soups and clouds"), near ones exactly. Before that,
/// vertices at the same position are welded and each edge-connected piece is wound
/// consistently and outward (see oriented()), so that mixed and inverted faces count with the
/// right sign. The distance is the exact distance to the nearest triangle (a bounding volume
/// hierarchy), signed by the winding number.

#include "Solid.h"
#include "TriangleMesh.h"

#include <cstddef>
#include <limits>
#include <vector>

namespace sph::geometry {

class MeshSolid final : public Solid {
public:
    /// Builds the hierarchy over @a mesh (which must have a triangle of non-zero area).
    explicit MeshSolid(const TriangleMesh& mesh);

    Box bounds() const override { return mBounds; }
    float signedDistance(const Vec3& p) const override;
    SurfacePoint closest(const Vec3& p) const override;
    /// windingNumber(p) >= 0.5; for a closed mesh answered from a grid of cached signs and
    /// distances wherever the surface is farther than a cell from the point (exactly: a point
    /// nearer to a cached node than that node is to the surface is on the node's side).
    bool inside(const Vec3& p) const override;
    /// Searches the hierarchy only within @a band of @a p.
    float bandedDistance(const Vec3& p, float band) const override;
    /// The mesh as the solid uses it (mesh()).
    TriangleMesh surfaceMesh(float) const override { return mMesh; }

    /// The generalised winding number of the (welded, oriented) mesh at @a p.
    double windingNumber(const Vec3& p) const;
    /// The mesh as the solid uses it: welded and oriented.
    const TriangleMesh& mesh() const { return mMesh; }
    /// What oriented() turned, and the topology of the mesh as given.
    std::size_t flippedTriangles() const { return mFlipped; }
    const MeshTopology& topology() const { return mTopology; }

private:
    struct Node {
        Box box;
        Eigen::Vector3d dipole = Eigen::Vector3d::Zero(); ///< sum of area vectors (a n)
        Eigen::Matrix3d moment = Eigen::Matrix3d::Zero(); ///< sum of (centroid - centre) (a n)^T
        Eigen::Vector3d centre = Eigen::Vector3d::Zero(); ///< area-weighted centroid
        double radius = 0;                                ///< of the triangles about centre
        std::uint32_t left = 0, right = 0;                ///< children (inner nodes)
        std::uint32_t first = 0, count = 0;               ///< triangles (leaves, count > 0)
    };
    std::uint32_t build(std::uint32_t first, std::uint32_t count);
    /// The nearest triangle's point to @a p: sets @a best (squared distance), @a point and @a tri;
    /// @a onFace (if given) tells whether the point lies inside that triangle, off its edges.
    /// With @a limit (a squared distance), only triangles nearer than that are looked at;
    /// @a best stays @a limit when there is none.
    void nearest(const Vec3& p, float& best, Vec3& point, std::uint32_t& tri,
                 bool* onFace = nullptr,
                 float limit = std::numeric_limits<float>::max()) const;
    /// The nearest triangle, as nearest() finds it.
    struct Nearest {
        float d2 = 0;               ///< squared distance (the limit when none is nearer)
        Vec3 point = Vec3::Zero();
        std::uint32_t tri = 0;
        bool face = false;          ///< the point lies inside the triangle, off its edges
    };
    Nearest nearestOf(const Vec3& p, float limit = std::numeric_limits<float>::max()) const;
    /// The grid's answer: 1 inside, 0 outside, -1 when the surface is too near to tell.
    int gridSide(const Vec3& p) const;
    /// Inside from the nearest triangle @a n when its point is off the triangle's edges (closed
    /// meshes), else the winding number.
    bool sideFromNearest(const Vec3& p, const Nearest& n) const;
    /// inside(), reusing @a known (the nearest triangle to @a p, if already found).
    bool side(const Vec3& p, const Nearest* known) const;

    TriangleMesh mMesh;
    MeshTopology mTopology;
    std::size_t mFlipped = 0;
    Box mBounds;
    std::vector<std::uint32_t> mOrder; ///< triangle indices in leaf order
    std::vector<Node> mNodes;
    std::vector<Eigen::Vector3f> mFaceNormals;

    /// Nodes of a regular grid over the bounds: the unsigned distance to the surface, negated
    /// inside (closed meshes only; empty otherwise).
    void buildSignGrid();
    std::vector<float> mGrid;
    Eigen::Vector3i mGridSize = Eigen::Vector3i::Zero(); ///< nodes per axis
    Vec3 mGridOrigin = Vec3::Zero();
    float mGridCell = 0;
};

} // namespace sph::geometry
