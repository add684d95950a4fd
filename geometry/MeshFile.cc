#include "MeshFile.h"

#include "Errors.h"
#include "PlyReader.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <cctype>
#include <cmath>
#include <filesystem>

namespace sph::geometry {
namespace {

std::string lowerExtension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext)
        c = char(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

void appendMesh(const aiMesh& in, TriangleMesh& out, const std::string& path) {
    const auto base = static_cast<std::uint32_t>(out.vertices.size());
    for (unsigned i = 0; i < in.mNumVertices; ++i) {
        const aiVector3D& p = in.mVertices[i];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            throw MeshFileError(path, "vertex " + std::to_string(i) + ": non-finite coordinate");
        out.vertices.emplace_back(p.x, p.y, p.z);
        if (in.mNormals)
            out.normals.emplace_back(in.mNormals[i].x, in.mNormals[i].y, in.mNormals[i].z);
    }
    for (unsigned f = 0; f < in.mNumFaces; ++f) {
        const aiFace& face = in.mFaces[f];
        if (face.mNumIndices != 3)
            continue; // points and lines left by triangulation
        Triangle t;
        for (unsigned k = 0; k < 3; ++k) {
            if (face.mIndices[k] >= in.mNumVertices)
                throw MeshFileError(path, "face " + std::to_string(f) + ": index out of range");
            t[k] = base + face.mIndices[k];
        }
        out.triangles.push_back(t);
    }
}

} // namespace

bool isMeshFileName(const std::string& path) {
    const std::string ext = lowerExtension(path);
    return ext == ".ply" || ext == ".obj" || ext == ".stl" || ext == ".off";
}

TriangleMesh readMeshFile(const std::string& path) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        throw MeshFileError(path, std::filesystem::exists(path, ec) ? "not a regular file"
                                                                    : "no such file");
    if (lowerExtension(path) == ".ply")
        return readPly(path);
    Assimp::Importer importer;
    importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                                aiPrimitiveType_POINT | aiPrimitiveType_LINE);
    const aiScene* scene = importer.ReadFile(
        path, aiProcess_Triangulate | aiProcess_GenSmoothNormals | aiProcess_SortByPType);
    if (!scene) {
        const std::string why = importer.GetErrorString();
        // What assimp says of a file of points and lines only (they are dropped above).
        if (why.find("No meshes remaining") != std::string::npos)
            throw MeshFileError(path, "holds no triangles");
        throw MeshFileError(path, "cannot read mesh: " + why);
    }
    TriangleMesh mesh;
    bool allNormals = true;
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        allNormals = allNormals && scene->mMeshes[m]->mNormals;
        appendMesh(*scene->mMeshes[m], mesh, path);
    }
    if (!allNormals)
        mesh.normals.clear();
    return mesh;
}

} // namespace sph::geometry
