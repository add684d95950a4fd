// Mesh files: assimp reads back what we wrote (counts, normals, winding), atomically written.
#include "TestHelpers.h"

#include <Files.h>

#include <surfacing/Errors.h>
#include <surfacing/MarchingCubes.h>
#include <surfacing/MeshIO.h>

#include <assimp/Importer.hpp>
#include <assimp/scene.h>

#include <fstream>

using namespace sph::surfacing;
using sph::surfacing::test::emptyFog;
using sph::test::scratchDir;

namespace {

TriangleMesh twoOctahedra() {
    auto grid = emptyFog(0.5);
    grid->tree().setValue(openvdb::Coord(0, 0, 0), 1.0f);
    grid->tree().setValue(openvdb::Coord(4, 0, 0), 1.0f);
    return marchingCubes(*grid, MarchingCubesSettings{});
}

std::size_t filesIn(const std::filesystem::path& dir) {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir))
        ++n;
    return n;
}

/// Re-import with assimp (no post-processing) and compare with @a mesh.
void expectReadsBack(const std::string& path, const TriangleMesh& mesh, bool indexed) {
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFile(path, 0);
    ASSERT_TRUE(scene) << importer.GetErrorString();
    ASSERT_EQ(1u, scene->mNumMeshes);
    const aiMesh* m = scene->mMeshes[0];
    ASSERT_EQ(mesh.triangles.size(), m->mNumFaces);
    ASSERT_TRUE(m->HasNormals());
    // The OBJ importer gives every face corner its own vertex; the PLY one keeps our indices.
    EXPECT_EQ(indexed ? mesh.points.size() : 3 * mesh.triangles.size(), m->mNumVertices);
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
        ASSERT_EQ(3u, m->mFaces[f].mNumIndices);
        for (unsigned c = 0; c < 3; ++c) {
            const unsigned i = m->mFaces[f].mIndices[c];
            const std::uint32_t ours = mesh.triangles[f][c];
            EXPECT_NEAR(mesh.points[ours][0], m->mVertices[i].x, 1e-5f);
            EXPECT_NEAR(mesh.points[ours][1], m->mVertices[i].y, 1e-5f);
            EXPECT_NEAR(mesh.points[ours][2], m->mVertices[i].z, 1e-5f);
            EXPECT_NEAR(mesh.normals[ours][0], m->mNormals[i].x, 1e-5f);
            EXPECT_NEAR(mesh.normals[ours][2], m->mNormals[i].z, 1e-5f);
        }
    }
}

} // namespace

TEST(MeshIO, PlyReadsBackWithIndicesAndNormals) {
    const auto dir = scratchDir("meshio_ply");
    const TriangleMesh mesh = twoOctahedra();
    ASSERT_EQ(16u, mesh.triangles.size());
    const std::string path = (dir / "m.ply").string();
    writeMesh(mesh, path, MeshFormat::Ply);
    expectReadsBack(path, mesh, true);
    // Binary, and nothing else left in the directory.
    std::ifstream f(path, std::ios::binary);
    std::string header(64, '\0');
    f.read(header.data(), 64);
    EXPECT_NE(std::string::npos, header.find("format binary_little_endian"));
    EXPECT_EQ(1u, filesIn(dir));
}

TEST(MeshIO, ObjReadsBackWithNormalsAndNoMaterialFile) {
    const auto dir = scratchDir("meshio_obj");
    const TriangleMesh mesh = twoOctahedra();
    const std::string path = (dir / "m.obj").string();
    writeMesh(mesh, path, MeshFormat::Obj);
    expectReadsBack(path, mesh, false);
    EXPECT_EQ(1u, filesIn(dir));
}

TEST(MeshIO, OverwritesAnExistingMeshWhole) {
    const auto dir = scratchDir("meshio_overwrite");
    const std::string path = (dir / "m.ply").string();
    std::ofstream(path) << "old";
    const TriangleMesh mesh = twoOctahedra();
    writeMesh(mesh, path, MeshFormat::Ply);
    expectReadsBack(path, mesh, true);
    EXPECT_EQ(1u, filesIn(dir));
}

TEST(MeshIO, FailureLeavesNothingBehind) {
    const auto dir = scratchDir("meshio_fail");
    const std::string path = (dir / "missing" / "m.ply").string();
    try {
        writeMesh(twoOctahedra(), path, MeshFormat::Ply);
        FAIL() << "no error";
    } catch (const MeshWriteError& e) {
        EXPECT_EQ(path, e.file());
    }
    EXPECT_EQ(0u, filesIn(dir));

    TriangleMesh broken = twoOctahedra();
    broken.normals.pop_back();
    EXPECT_THROW(writeMesh(broken, (dir / "b.ply").string(), MeshFormat::Ply), MeshWriteError);
    EXPECT_EQ(0u, filesIn(dir));
}

TEST(MeshIO, ParsesFormats) {
    EXPECT_EQ(MeshFormat::Ply, parseMeshFormat("ply"));
    EXPECT_EQ(MeshFormat::Obj, parseMeshFormat("obj"));
    EXPECT_THROW(parseMeshFormat("stl"), SettingsError);
    EXPECT_EQ(".ply", extension(MeshFormat::Ply));
}

TEST(MeshIO, EmptyMeshGivesAValidEmptyFile) {
    const auto dir = scratchDir("meshio_empty");
    for (MeshFormat format : {MeshFormat::Ply, MeshFormat::Obj}) {
        const std::string path = (dir / ("e" + extension(format))).string();
        writeMesh(TriangleMesh{}, path, format);
        ASSERT_TRUE(std::filesystem::exists(path));
        std::ifstream f(path, std::ios::binary);
        std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
        if (format == MeshFormat::Ply) {
            EXPECT_EQ(0u, text.find("ply\nformat binary_little_endian 1.0\n"));
            EXPECT_NE(std::string::npos, text.find("element vertex 0\n"));
            EXPECT_NE(std::string::npos, text.find("element face 0\n"));
            EXPECT_EQ(text.size() - std::string("end_header\n").size(), text.find("end_header\n"));
        } else {
            EXPECT_EQ(std::string::npos, text.find("\nf "));
            EXPECT_EQ(std::string::npos, text.find("\nv "));
        }
    }
    EXPECT_EQ(2u, filesIn(dir));
}
