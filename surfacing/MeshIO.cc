#include "MeshIO.h"

#include "Errors.h"

#include <assimp/Exporter.hpp>
#include <assimp/material.h>
#include <assimp/scene.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <system_error>

#include <unistd.h>

namespace sph::surfacing {

namespace {

/// An assimp scene holding one mesh with one default material (assimp's exporters require a
/// material and a root node referencing the mesh). The scene's destructor frees it all.
std::unique_ptr<aiScene> makeScene(const TriangleMesh& mesh) {
    auto scene = std::make_unique<aiScene>();
    scene->mNumMaterials = 1;
    scene->mMaterials = new aiMaterial* [1] { new aiMaterial() };
    scene->mNumMeshes = 1;
    scene->mMeshes = new aiMesh* [1] { new aiMesh() };
    scene->mRootNode = new aiNode();
    scene->mRootNode->mNumMeshes = 1;
    scene->mRootNode->mMeshes = new unsigned int[1]{0};

    aiMesh* out = scene->mMeshes[0];
    out->mMaterialIndex = 0;
    out->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
    out->mNumVertices = static_cast<unsigned int>(mesh.points.size());
    out->mVertices = new aiVector3D[mesh.points.size()];
    out->mNormals = new aiVector3D[mesh.points.size()];
    for (std::size_t i = 0; i < mesh.points.size(); ++i) {
        out->mVertices[i] = aiVector3D(mesh.points[i][0], mesh.points[i][1], mesh.points[i][2]);
        out->mNormals[i] = aiVector3D(mesh.normals[i][0], mesh.normals[i][1], mesh.normals[i][2]);
    }
    out->mNumFaces = static_cast<unsigned int>(mesh.triangles.size());
    out->mFaces = new aiFace[mesh.triangles.size()];
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
        aiFace& face = out->mFaces[i];
        face.mNumIndices = 3;
        face.mIndices =
            new unsigned int[3]{mesh.triangles[i][0], mesh.triangles[i][1], mesh.triangles[i][2]};
    }
    return scene;
}

std::string temporaryName(const std::filesystem::path& path) {
    static std::atomic<unsigned> counter{0};
    return (path.parent_path() /
            ("." + path.filename().string() + ".tmp" + std::to_string(::getpid()) + "_" +
             std::to_string(counter++) + path.extension().string()))
        .string();
}

} // namespace

MeshFormat parseMeshFormat(const std::string& name) {
    if (name == "ply")
        return MeshFormat::Ply;
    if (name == "obj")
        return MeshFormat::Obj;
    throw SettingsError("", "unknown mesh format '" + name + "' (expected ply or obj)");
}

std::string extension(MeshFormat format) {
    return format == MeshFormat::Ply ? ".ply" : ".obj";
}

void writeMesh(const TriangleMesh& mesh, const std::string& path, MeshFormat format) {
    if (mesh.normals.size() != mesh.points.size()) {
        throw MeshWriteError(path, "mesh has " + std::to_string(mesh.points.size()) +
                                       " points but " + std::to_string(mesh.normals.size()) +
                                       " normals");
    }
    const std::filesystem::path target(path);
    std::error_code ec;
    const std::filesystem::path dir = target.parent_path().empty() ? "." : target.parent_path();
    if (!std::filesystem::is_directory(dir, ec)) {
        throw MeshWriteError(path, "directory " + dir.string() + " does not exist");
    }

    // The bytes are made in memory and written here: assimp's file writer ignores failed
    // writes (a full disk gave a truncated mesh under the final name).
    std::string bytes;
    if (mesh.points.empty() && format == MeshFormat::Ply) {
        // assimp refuses to export a PLY without vertices; a frame without fluid above the
        // iso value still gets its (empty, valid) mesh so that sequences have no gaps.
        bytes = "ply\nformat binary_little_endian 1.0\ncomment Created by sph_surface (empty)\n"
                "element vertex 0\nproperty float x\nproperty float y\nproperty float z\n"
                "property float nx\nproperty float ny\nproperty float nz\n"
                "element face 0\nproperty list uchar int vertex_indices\nend_header\n";
    } else {
        const std::unique_ptr<aiScene> scene = makeScene(mesh);
        Assimp::Exporter exporter;
        // "objnomtl": OBJ without a material library beside it.
        const char* formatId = format == MeshFormat::Ply ? "plyb" : "objnomtl";
        const aiExportDataBlob* blob = exporter.ExportToBlob(scene.get(), formatId);
        if (!blob) {
            throw MeshWriteError(path,
                                 std::string("assimp export failed: ") + exporter.GetErrorString());
        }
        bytes.assign(static_cast<const char*>(blob->data), blob->size);
    }

    const std::string tmp = temporaryName(target);
    errno = 0;
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f)
        throw MeshWriteError(path, "cannot create " + tmp + ": " + std::strerror(errno));
    const bool written = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size() &&
                         std::fflush(f) == 0;
    const int writeErrno = errno;
    const bool closed = std::fclose(f) == 0;
    if (!written || !closed) {
        const int err = written ? errno : writeErrno;
        std::filesystem::remove(tmp, ec);
        throw MeshWriteError(path, "cannot write " + std::to_string(bytes.size()) + " bytes: " +
                                       (err ? std::strerror(err) : "write failed"));
    }
    std::filesystem::rename(tmp, target, ec);
    if (ec) {
        const std::string why = ec.message();
        std::filesystem::remove(tmp, ec);
        throw MeshWriteError(path, "cannot rename the temporary file into place: " + why);
    }
}

} // namespace sph::surfacing
