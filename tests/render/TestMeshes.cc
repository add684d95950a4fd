#include "TestMeshes.h"

#include <assimp/Exporter.hpp>
#include <assimp/scene.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <unistd.h>

namespace sph {
namespace render {
namespace test {

Mesh makeSphere(const Eigen::Vector3f& center, float r, int segments, int rings) {
    Mesh mesh;
    const float pi = 3.14159265358979f;
    for (int j = 0; j <= rings; ++j) {
        const float theta = pi * float(j) / float(rings);
        for (int i = 0; i <= segments; ++i) {
            const float phi = 2.0f * pi * float(i) / float(segments);
            const Eigen::Vector3f n(std::sin(theta) * std::cos(phi), std::cos(theta),
                                    -std::sin(theta) * std::sin(phi));
            const Eigen::Vector3f p = center + r * n;
            mesh.positions.insert(mesh.positions.end(), {p.x(), p.y(), p.z()});
            mesh.normals.insert(mesh.normals.end(), {n.x(), n.y(), n.z()});
        }
    }
    for (int j = 0; j < rings; ++j) {
        for (int i = 0; i < segments; ++i) {
            const uint32_t a = uint32_t(j * (segments + 1) + i), b = a + uint32_t(segments + 1);
            mesh.indices.insert(mesh.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
        }
    }
    computeBounds(mesh);
    return mesh;
}

Mesh makeBox(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
    Mesh mesh;
    // For each axis and side: the normal and the four corners, counter-clockwise from outside.
    for (int axis = 0; axis < 3; ++axis) {
        for (int side = 0; side < 2; ++side) {
            Eigen::Vector3f n = Eigen::Vector3f::Zero();
            n[axis] = side ? 1.0f : -1.0f;
            const int u = (axis + 1) % 3, v = (axis + 2) % 3;
            const uint32_t base = uint32_t(mesh.vertexCount());
            const float uv[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
            for (const auto& c : uv) {
                Eigen::Vector3f p;
                p[axis] = side ? hi[axis] : lo[axis];
                p[u] = c[0] ? hi[u] : lo[u];
                p[v] = c[1] ? hi[v] : lo[v];
                mesh.positions.insert(mesh.positions.end(), {p.x(), p.y(), p.z()});
                mesh.normals.insert(mesh.normals.end(), {n.x(), n.y(), n.z()});
            }
            if (side) {
                mesh.indices.insert(mesh.indices.end(),
                                    {base, base + 1, base + 2, base, base + 2, base + 3});
            } else {
                mesh.indices.insert(mesh.indices.end(),
                                    {base, base + 2, base + 1, base, base + 3, base + 2});
            }
        }
    }
    computeBounds(mesh);
    return mesh;
}

Mesh makeQuad(float h, float z) {
    Mesh mesh;
    mesh.positions = {-h, -h, z, h, -h, z, h, h, z, -h, h, z};
    mesh.normals = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
    mesh.indices = {0, 1, 2, 0, 2, 3};
    computeBounds(mesh);
    return mesh;
}

void writeMesh(const std::string& path, const Mesh& mesh, const std::string& format) {
    aiScene scene;
    scene.mRootNode = new aiNode();
    scene.mRootNode->mNumMeshes = 1;
    scene.mRootNode->mMeshes = new unsigned[1]{0};
    scene.mNumMaterials = 1;
    scene.mMaterials = new aiMaterial* [1] { new aiMaterial() };
    scene.mNumMeshes = 1;
    auto* out = new aiMesh();
    scene.mMeshes = new aiMesh* [1] { out };
    out->mMaterialIndex = 0;
    out->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
    out->mNumVertices = unsigned(mesh.vertexCount());
    out->mVertices = new aiVector3D[out->mNumVertices];
    out->mNormals = new aiVector3D[out->mNumVertices];
    for (unsigned i = 0; i < out->mNumVertices; ++i) {
        out->mVertices[i] =
            aiVector3D(mesh.positions[3 * i], mesh.positions[3 * i + 1], mesh.positions[3 * i + 2]);
        out->mNormals[i] =
            aiVector3D(mesh.normals[3 * i], mesh.normals[3 * i + 1], mesh.normals[3 * i + 2]);
    }
    out->mNumFaces = unsigned(mesh.triangleCount());
    out->mFaces = new aiFace[out->mNumFaces];
    for (unsigned f = 0; f < out->mNumFaces; ++f) {
        out->mFaces[f].mNumIndices = 3;
        out->mFaces[f].mIndices =
            new unsigned[3]{mesh.indices[3 * f], mesh.indices[3 * f + 1], mesh.indices[3 * f + 2]};
    }
    Assimp::Exporter exporter;
    if (exporter.Export(&scene, format, path) != AI_SUCCESS) {
        throw std::runtime_error(path + ": assimp export failed: " + exporter.GetErrorString());
    }
}

std::string makeTempFolder(const std::string& name) {
    static int counter = 0;
    const std::filesystem::path folder =
        std::filesystem::temp_directory_path() /
        ("sph_render_test_" + name + "_" + std::to_string(::getpid()) + "_" +
         std::to_string(counter++));
    std::filesystem::remove_all(folder);
    std::filesystem::create_directories(folder);
    return folder.string();
}

} // namespace test
} // namespace render
} // namespace sph
