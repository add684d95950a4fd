#include "VdbMesher.h"

#include "MeshStats.h"

#include <openvdb/tools/VolumeToMesh.h>

namespace sph::surfacing {

TriangleMesh vdbVolumeToMesh(const openvdb::FloatGrid& grid, float isoValue, double adaptivity) {
    std::vector<openvdb::Vec3s> points;
    std::vector<openvdb::Vec3I> triangles;
    std::vector<openvdb::Vec4I> quads;
    openvdb::tools::volumeToMesh(grid, points, triangles, quads, isoValue, adaptivity,
                                 /*relaxDisorientedTriangles=*/true);

    // volumeToMesh calls value < iso inside; for grids not tagged as level sets it inverts
    // the orientation, so for both a fog density and a level set its polygons come out
    // clockwise seen from outside the fluid (checked by TestVdbMesher): reverse them.
    TriangleMesh mesh;
    mesh.points.resize(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
        mesh.points[i] = {points[i][0], points[i][1], points[i][2]};
    }
    mesh.triangles.reserve(triangles.size() + 2 * quads.size());
    for (const openvdb::Vec3I& t : triangles)
        mesh.triangles.push_back({t[0], t[2], t[1]});
    for (const openvdb::Vec4I& q : quads) {
        mesh.triangles.push_back({q[0], q[2], q[1]});
        mesh.triangles.push_back({q[0], q[3], q[2]});
    }
    mesh.normals = areaWeightedNormals(mesh);
    return mesh;
}

} // namespace sph::surfacing
