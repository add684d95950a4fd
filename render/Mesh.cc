#include "Mesh.h"

#include "Errors.h"
#include "PlyCheck.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <cctype>
#include <cmath>
#include <filesystem>

namespace sph {
namespace render {

namespace {

void appendMesh(const aiMesh& in, Mesh& out, const std::string& path)
{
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
            if (std::isfinite(len) && len > 0.0f) n = v / len;
        }
        out.normals.insert(out.normals.end(), {n.x(), n.y(), n.z()});
    }
    for (unsigned f = 0; f < in.mNumFaces; ++f) {
        const aiFace& face = in.mFaces[f];
        if (face.mNumIndices != 3) continue; // points and lines left by triangulation
        for (unsigned k = 0; k < 3; ++k) {
            if (face.mIndices[k] >= in.mNumVertices) {
                throw MeshError(path, "face " + std::to_string(f) + ": index out of range");
            }
            out.indices.push_back(base + face.mIndices[k]);
        }
    }
}

} // namespace

void computeBounds(Mesh& mesh)
{
    mesh.bounds = Bounds();
    for (size_t i = 0; i + 2 < mesh.positions.size(); i += 3) {
        mesh.bounds.add(Eigen::Vector3f(mesh.positions[i], mesh.positions[i + 1],
                                        mesh.positions[i + 2]));
    }
}

Mesh loadMesh(const std::string& path)
{
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
        throw MeshError(path, "no such file");
    }
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (ext == ".ply") checkPly(path); // assimp hangs or crashes on malformed PLY files
    Assimp::Importer importer;
    // Points and lines are dropped so that only triangles reach the renderer.
    importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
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
