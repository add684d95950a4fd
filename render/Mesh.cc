#include "Mesh.h"

#include "Errors.h"

#include <geometry/Errors.h>
#include <geometry/MeshFile.h>

#include <Eigen/Geometry>
#include <cmath>

namespace sph {
namespace render {

void computeNormals(Mesh& mesh, bool keepGiven) {
    const size_t n = mesh.vertexCount();
    mesh.normals.resize(n * 3, 0.0f);
    std::vector<bool> given(n, false);
    for (size_t i = 0; keepGiven && i < n; ++i) {
        Eigen::Map<Eigen::Vector3f> v(&mesh.normals[3 * i]);
        const float len = v.norm();
        if (std::isfinite(len) && len > 0.0f) {
            v /= len;
            given[i] = true;
        }
    }
    std::vector<Eigen::Vector3f> sum(n, Eigen::Vector3f::Zero());
    const auto position = [&mesh](uint32_t i) {
        return Eigen::Vector3f(mesh.positions[3 * i], mesh.positions[3 * i + 1],
                               mesh.positions[3 * i + 2]);
    };
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const uint32_t a = mesh.indices[t], b = mesh.indices[t + 1], c = mesh.indices[t + 2];
        // Twice the area times the unit normal: larger faces weigh more.
        const Eigen::Vector3f f = (position(b) - position(a)).cross(position(c) - position(a));
        sum[a] += f;
        sum[b] += f;
        sum[c] += f;
    }
    for (size_t i = 0; i < n; ++i) {
        if (given[i])
            continue;
        const float len = sum[i].norm();
        const Eigen::Vector3f v =
            len > 0.0f ? Eigen::Vector3f(sum[i] / len) : Eigen::Vector3f::UnitY();
        mesh.normals[3 * i] = v.x();
        mesh.normals[3 * i + 1] = v.y();
        mesh.normals[3 * i + 2] = v.z();
    }
}

void computeBounds(Mesh& mesh) {
    mesh.bounds = Bounds();
    for (size_t i = 0; i + 2 < mesh.positions.size(); i += 3) {
        mesh.bounds.add(
            Eigen::Vector3f(mesh.positions[i], mesh.positions[i + 1], mesh.positions[i + 2]));
    }
}

Mesh loadMesh(const std::string& path) {
    geometry::TriangleMesh in;
    try {
        in = geometry::readMeshFile(path);
    } catch (const geometry::MeshFileError& e) {
        throw MeshError(e.file(), e.problem());
    }
    Mesh mesh;
    if (in.triangles.empty())
        return mesh;
    mesh.positions.reserve(3 * in.vertices.size());
    for (const Eigen::Vector3f& v : in.vertices)
        mesh.positions.insert(mesh.positions.end(), {v.x(), v.y(), v.z()});
    mesh.indices.reserve(3 * in.triangles.size());
    for (const geometry::Triangle& t : in.triangles)
        mesh.indices.insert(mesh.indices.end(), {t[0], t[1], t[2]});
    const bool haveNormals = in.normals.size() == in.vertices.size();
    if (haveNormals) {
        mesh.normals.reserve(3 * in.normals.size());
        for (const Eigen::Vector3f& n : in.normals)
            mesh.normals.insert(mesh.normals.end(), {n.x(), n.y(), n.z()});
    }
    computeNormals(mesh, haveNormals);
    computeBounds(mesh);
    return mesh;
}

} // namespace render
} // namespace sph
