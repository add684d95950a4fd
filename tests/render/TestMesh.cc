#include "TestMeshes.h"

#include <render/Errors.h>
#include <render/Mesh.h>

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

namespace fs = std::filesystem;
using namespace sph::render;

namespace {

float maxNormalError(const Mesh& mesh, const Eigen::Vector3f& center) {
    float worst = 0.0f;
    for (size_t i = 0; i < mesh.vertexCount(); ++i) {
        const Eigen::Vector3f p(mesh.positions[3 * i], mesh.positions[3 * i + 1],
                                mesh.positions[3 * i + 2]);
        const Eigen::Vector3f n(mesh.normals[3 * i], mesh.normals[3 * i + 1],
                                mesh.normals[3 * i + 2]);
        worst = std::max(worst, (n - (p - center).normalized()).norm());
    }
    return worst;
}

} // namespace

TEST(Mesh, BinaryPlyFromAssimpRoundTrips) {
    const std::string folder = test::makeTempFolder("ply");
    const Eigen::Vector3f center(1.0f, 2.0f, -0.5f);
    const Mesh sphere = test::makeSphere(center, 0.25f, 16, 8);
    test::writeMesh(folder + "/dam_0001.ply", sphere, "plyb");
    const Mesh loaded = loadMesh(folder + "/dam_0001.ply");
    EXPECT_EQ(sphere.triangleCount(), loaded.triangleCount());
    ASSERT_EQ(loaded.positions.size(), loaded.normals.size());
    EXPECT_LT(maxNormalError(loaded, center), 1e-4f);
    EXPECT_NEAR(0.75f, loaded.bounds.min.x(), 1e-5f);
    EXPECT_NEAR(1.25f, loaded.bounds.max.x(), 1e-5f);
    EXPECT_NEAR(1.75f, loaded.bounds.min.y(), 1e-5f);
    EXPECT_NEAR(2.25f, loaded.bounds.max.y(), 1e-5f);
    fs::remove_all(folder);
}

TEST(Mesh, ObjWithoutNormalsGetsThemGenerated) {
    const std::string folder = test::makeTempFolder("obj");
    // A unit right triangle in the xy plane, counter-clockwise from +z: normal +z.
    std::ofstream(folder + "/tri_0001.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    const Mesh mesh = loadMesh(folder + "/tri_0001.obj");
    ASSERT_EQ(1u, mesh.triangleCount());
    ASSERT_EQ(3u, mesh.vertexCount());
    for (size_t i = 0; i < 3; ++i) {
        EXPECT_NEAR(0.0f, mesh.normals[3 * i], 1e-6f);
        EXPECT_NEAR(0.0f, mesh.normals[3 * i + 1], 1e-6f);
        EXPECT_NEAR(1.0f, mesh.normals[3 * i + 2], 1e-6f);
    }
    fs::remove_all(folder);
}

TEST(Mesh, QuadsAreTriangulated) {
    const std::string folder = test::makeTempFolder("quad");
    std::ofstream(folder + "/q.obj") << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
    EXPECT_EQ(2u, loadMesh(folder + "/q.obj").triangleCount());
    fs::remove_all(folder);
}

TEST(Mesh, BrokenAndMissingFilesThrowMeshErrorNamingTheFile) {
    const std::string folder = test::makeTempFolder("broken");
    const std::string garbage = folder + "/dam_0002.ply";
    std::ofstream(garbage) << "ply\nformat binary_little_endian 1.0\nelement vertex 100\n";
    try {
        loadMesh(garbage);
        FAIL() << "a truncated PLY loaded";
    } catch (const MeshError& e) {
        EXPECT_EQ(garbage, e.file());
        EXPECT_EQ(0u, std::string(e.what()).find(garbage + ": ")) << e.what();
    }
    const std::string missing = folder + "/dam_0003.ply";
    try {
        loadMesh(missing);
        FAIL() << "a missing file loaded";
    } catch (const MeshError& e) {
        EXPECT_EQ(missing + ": no such file", std::string(e.what()));
    }
    fs::remove_all(folder);
}

namespace {

std::string readAll(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void writeAll(const std::string& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary) << bytes;
}

} // namespace

// Assimp 5.2 hangs on a PLY header without end_header and crashes on a short binary body;
// loadMesh must turn every such file into a MeshError.
TEST(Mesh, TruncatedBinaryPlyIsAnErrorAtEveryCut) {
    const std::string folder = test::makeTempFolder("cut");
    const std::string good = folder + "/good.ply";
    test::writeMesh(good, test::makeSphere(Eigen::Vector3f::Zero(), 1.0f, 8, 4), "plyb");
    const std::string bytes = readAll(good);
    const size_t header = bytes.find("end_header\n") + 11;
    ASSERT_GT(bytes.size(), header + 100);
    const std::string cut = folder + "/cut.ply";
    for (const size_t length : {size_t(0), size_t(4), header - 5, header, header + 1, header + 13,
                                (header + bytes.size()) / 2, bytes.size() - 1}) {
        writeAll(cut, bytes.substr(0, length));
        EXPECT_THROW(loadMesh(cut), MeshError) << "cut at " << length << " of " << bytes.size();
    }
    EXPECT_NO_THROW(loadMesh(good));
    fs::remove_all(folder);
}

TEST(Mesh, PlyFaceNamingAMissingVertexIsAnError) {
    const std::string folder = test::makeTempFolder("plyindex");
    const std::string path = folder + "/bad.ply";
    std::ofstream(path) << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                           "property float y\nproperty float z\nelement face 1\n"
                           "property list uchar int vertex_indices\nend_header\n"
                           "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n";
    try {
        loadMesh(path);
        FAIL() << "loaded a face with a missing vertex";
    } catch (const MeshError& e) {
        EXPECT_EQ(path + ": PLY body: face 0 vertex_indices names vertex 3 of 3",
                  std::string(e.what()));
    }
    // The same with a valid index loads, in ASCII and in big-endian binary.
    std::ofstream(path) << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                           "property float y\nproperty float z\nelement face 1\n"
                           "property list uchar int vertex_indices\nend_header\n"
                           "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    EXPECT_EQ(1u, loadMesh(path).triangleCount());
    std::string big = "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty float x\n"
                      "property float y\nproperty float z\nelement face 1\n"
                      "property list uchar int vertex_indices\nend_header\n";
    const float v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    for (float f : v) {
        uint32_t u;
        std::memcpy(&u, &f, 4);
        for (int b = 3; b >= 0; --b)
            big += char((u >> (8 * b)) & 0xff);
    }
    big += char(3);
    for (int i : {0, 1, 2})
        big += std::string({0, 0, 0, char(i)});
    writeAll(path, big);
    const Mesh mesh = loadMesh(path);
    EXPECT_EQ(1u, mesh.triangleCount());
    EXPECT_FLOAT_EQ(1.0f, mesh.bounds.max.x());
    fs::remove_all(folder);
}

TEST(Mesh, EmptyPlyIsAnEmptyMesh) {
    const std::string folder = test::makeTempFolder("emptyply");
    const std::string path = folder + "/dam_0009.ply";
    // As a writer would leave it for a frame with no surface (assimp refuses to export one).
    std::ofstream(path, std::ios::binary)
        << "ply\nformat binary_little_endian 1.0\nelement vertex 0\nproperty float x\n"
           "property float y\nproperty float z\nelement face 0\n"
           "property list uchar int vertex_indices\nend_header\n";
    const Mesh mesh = loadMesh(path);
    EXPECT_EQ(0u, mesh.triangleCount());
    EXPECT_TRUE(mesh.bounds.empty());
    fs::remove_all(folder);
}

// Assimp 5.2's own PLY reader drops a 0x0A byte right after end_header (assimp issue #5341)
// and scrambles such files; the PLY reader must give back exactly what assimp's exporter wrote.
TEST(Mesh, BinaryPlyStartingWithANewlineByteReadsExactly) {
    const std::string folder = test::makeTempFolder("newline");
    Mesh sphere = test::makeSphere(Eigen::Vector3f::Zero(), 1.0f, 12, 6);
    uint32_t bits = 0x3f80000a; // 1.0000012f: its first byte in little-endian order is '\n'
    std::memcpy(&sphere.positions[0], &bits, 4);
    const std::string path = folder + "/dam_0001.ply";
    test::writeMesh(path, sphere, "plyb");
    const std::string bytes = readAll(path);
    ASSERT_EQ('\n', bytes[bytes.find("end_header\n") + 11]);
    const Mesh loaded = loadMesh(path);
    EXPECT_EQ(sphere.positions, loaded.positions);
    EXPECT_EQ(sphere.indices, loaded.indices);
    ASSERT_EQ(sphere.normals.size(), loaded.normals.size());
    for (size_t i = 0; i < sphere.normals.size(); ++i) {
        EXPECT_NEAR(sphere.normals[i], loaded.normals[i], 1e-6f);
    }
    fs::remove_all(folder);
}

TEST(Mesh, PlyWithoutNormalsGetsAreaWeightedOnes) {
    const std::string folder = test::makeTempFolder("plynormals");
    const std::string path = folder + "/q.ply";
    // A unit square as one quad, counter-clockwise from +z: fanned into two triangles.
    std::ofstream(path) << "ply\nformat ascii 1.0\ncomment no normals\nelement vertex 4\n"
                           "property double x\nproperty double y\nproperty double z\n"
                           "element face 1\nproperty list uchar uint vertex_index\nend_header\n"
                           "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";
    const Mesh mesh = loadMesh(path);
    EXPECT_EQ((std::vector<uint32_t>{0, 1, 2, 0, 2, 3}), mesh.indices);
    EXPECT_EQ((std::vector<float>{0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1}), mesh.normals);
    fs::remove_all(folder);
}
