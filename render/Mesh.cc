#include "Mesh.h"

#include "Errors.h"
#include "PlyReader.h"

#include <Eigen/Geometry>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <cctype>
#include <cmath>
#include <filesystem>

namespace sph {
namespace render {

namespace {

void appendMesh(const aiMesh& in, Mesh& out, const std::string& path) {
    const uint32_t base = static_cast<uint32_t>(out.vertexCount());
    for (unsigned i = 0; i < in.mNumVertices; ++i) {
        const aiVector3D& p = in.mVertices[i];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
            throw MeshError(path, "vertex " + std::to_string(i) + ": non-finite coordinate");
        }
        out.positions.insert(out.positions.end(), {p.x, p.y, p.z});
        Eigen::Vector3f n(0.0f, 1.0f, 0.0f);
        if (in.mNormals) {
            const aiVector3D& m = in.mNormals[i];
            const Eigen::Vector3f v(m.x, m.y, m.z);
            const float len = v.norm();
            if (std::isfinite(len) && len > 0.0f)
                n = v / len;
        }
        out.normals.insert(out.normals.end(), {n.x(), n.y(), n.z()});
    }
    for (unsigned f = 0; f < in.mNumFaces; ++f) {
        const aiFace& face = in.mFaces[f];
        if (face.mNumIndices != 3)
            continue; // points and lines left by triangulation
        for (unsigned k = 0; k < 3; ++k) {
            if (face.mIndices[k] >= in.mNumVertices) {
                throw MeshError(path, "face " + std::to_string(f) + ": index out of range");
            }
            out.indices.push_back(base + face.mIndices[k]);
        }
    }
}

} // namespace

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
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
        throw MeshError(path, "no such file");
    }
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext)
        c = char(std::tolower(static_cast<unsigned char>(c)));
    if (ext == ".ply")
        return readPly(path); // see PlyReader.h for why not assimp
    Assimp::Importer importer;
    // Points and lines are dropped so that only triangles reach the renderer.
    importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                                aiPrimitiveType_POINT | aiPrimitiveType_LINE);
    const aiScene* scene = importer.ReadFile(
        path, aiProcess_Triangulate | aiProcess_GenSmoothNormals | aiProcess_SortByPType);
    if (!scene) {
        throw MeshError(path, std::string("cannot read mesh: ") + importer.GetErrorString());
    }
    Mesh mesh;
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        appendMesh(*scene->mMeshes[m], mesh, path);
    }
    computeBounds(mesh);
    return mesh;
}

} // namespace render
} // namespace sph
