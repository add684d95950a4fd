// Mesh files through readMeshFile: OBJ, STL (ASCII) and PLY give the same triangles; a
// missing or broken file is an error naming it.
#include <Files.h>
#include <geometry/Errors.h>
#include <geometry/MeshFile.h>

#include <gtest/gtest.h>

#include <fstream>

using namespace sph;
using namespace sph::geometry;
namespace fs = std::filesystem;

namespace {

fs::path write(const fs::path& dir, const std::string& name, const std::string& text) {
    const fs::path p = dir / name;
    std::ofstream(p) << text;
    return p;
}

const char* kTetraObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
                        "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

} // namespace

TEST(MeshFile, ObjPlyAndStlGiveTheSameTetrahedron) {
    const fs::path dir = sph::test::scratchDir("meshfile_formats");
    const TriangleMesh obj = readMeshFile(write(dir, "t.obj", kTetraObj).string());
    ASSERT_EQ(obj.triangles.size(), 4u);
    EXPECT_NEAR(signedVolume(obj), 1.0 / 6.0, 1e-7);
    const TriangleMesh ply = readMeshFile(
        write(dir, "t.ply",
              "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
              "property float z\nelement face 4\nproperty list uchar int vertex_indices\n"
              "end_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n")
            .string());
    ASSERT_EQ(ply.triangles.size(), 4u);
    EXPECT_NEAR(signedVolume(ply), 1.0 / 6.0, 1e-7);
    std::string stl = "solid t\n";
    const float v[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    const int f[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    for (const auto& t : f) {
        stl += "facet normal 0 0 0\nouter loop\n";
        for (int k : t)
            stl += "vertex " + std::to_string(v[k][0]) + " " + std::to_string(v[k][1]) + " " +
                   std::to_string(v[k][2]) + "\n";
        stl += "endloop\nendfacet\n";
    }
    stl += "endsolid t\n";
    const TriangleMesh s = readMeshFile(write(dir, "t.stl", stl).string());
    ASSERT_EQ(s.triangles.size(), 4u);
    EXPECT_NEAR(signedVolume(s), 1.0 / 6.0, 1e-7);
    EXPECT_EQ(analyse(s).boundaryEdges, 0u); // STL's unshared vertices weld shut
}

TEST(MeshFile, ErrorsNameTheFile) {
    const fs::path dir = sph::test::scratchDir("meshfile_errors");
    const auto message = [](const fs::path& p) {
        try {
            readMeshFile(p.string());
        } catch (const MeshFileError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_EQ(message(dir / "none.obj"), (dir / "none.obj").string() + ": no such file");
    EXPECT_EQ(message(dir), dir.string() + ": not a regular file");
    const fs::path nan = write(dir, "nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n");
    EXPECT_NE(message(nan).find("non-finite coordinate"), std::string::npos) << message(nan);
    const fs::path junk = write(dir, "junk.stl", "\x01\x02 not a mesh");
    EXPECT_NE(message(junk).rfind(junk.string() + ": ", 0), std::string::npos) << message(junk);
}

TEST(MeshFile, KnownExtensions) {
    EXPECT_TRUE(isMeshFileName("a/b.PLY"));
    EXPECT_TRUE(isMeshFileName("x.obj"));
    EXPECT_TRUE(isMeshFileName("x.Stl"));
    EXPECT_FALSE(isMeshFileName("x.vdb"));
    EXPECT_FALSE(isMeshFileName("obj"));
}
