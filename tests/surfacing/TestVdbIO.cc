// Reading frame files: every way of failing is a FrameReadError naming the file.
#include "TestHelpers.h"

#include <Files.h>

#include <surfacing/Errors.h>
#include <surfacing/VdbIO.h>

#include <fstream>

using namespace sph::surfacing;
using sph::surfacing::test::emptyFog;
using sph::test::scratchDir;

namespace {

std::string writeVdb(const std::filesystem::path& path, openvdb::GridPtrVec grids) {
    openvdb::io::File(path.string()).write(grids);
    return path.string();
}

openvdb::FloatGrid::Ptr smallDensity() {
    auto grid = emptyFog(0.1);
    grid->tree().fill(openvdb::CoordBBox(openvdb::Coord(0), openvdb::Coord(20)), 1.0f, true);
    grid->tree().voxelizeActiveTiles();
    return grid;
}

/// The message of the FrameReadError that reading throws ("" if none).
std::string readError(const std::string& path, const std::string& gridName = "density") {
    try {
        readFloatGrid(path, gridName);
    } catch (const FrameReadError& e) {
        EXPECT_EQ(path, e.file());
        return e.what();
    }
    return "";
}

} // namespace

TEST(VdbIO, ReadsTheNamedFloatGrid) {
    const auto dir = scratchDir("vdbio_ok");
    auto vel = openvdb::Vec3fGrid::create();
    vel->setName("vel");
    const std::string path = writeVdb(dir / "f_0001.vdb", {smallDensity(), vel});
    const auto grid = readFloatGrid(path, "density");
    ASSERT_TRUE(grid);
    EXPECT_EQ(21u * 21u * 21u, grid->tree().activeVoxelCount());
    EXPECT_NEAR(0.1, grid->voxelSize()[0], 1e-12);
}

TEST(VdbIO, MissingFile) {
    const auto dir = scratchDir("vdbio_missing");
    const std::string path = (dir / "nope.vdb").string();
    EXPECT_EQ(path + ": no such file", readError(path));
}

TEST(VdbIO, NotAVdbFile) {
    const auto dir = scratchDir("vdbio_text");
    const std::string path = (dir / "text.vdb").string();
    std::ofstream(path) << "this is not a VDB file\n";
    EXPECT_NE(std::string::npos, readError(path).find(path + ": not a readable VDB file"));
    const std::string empty = (dir / "empty.vdb").string();
    std::ofstream{empty};
    EXPECT_NE(std::string::npos, readError(empty).find(empty + ": not a readable VDB file"));
}

TEST(VdbIO, TruncatedFile) {
    const auto dir = scratchDir("vdbio_truncated");
    const std::string path = writeVdb(dir / "whole.vdb", {smallDensity()});
    const auto size = std::filesystem::file_size(path);
    for (double fraction : {0.9, 0.5, 0.2, 0.05}) {
        const std::string cut =
            (dir / ("cut" + std::to_string(int(fraction * 100)) + ".vdb")).string();
        std::filesystem::copy_file(path, cut);
        std::filesystem::resize_file(cut, std::uintmax_t(double(size) * fraction));
        const std::string message = readError(cut);
        EXPECT_EQ(0u, message.find(cut + ": ")) << fraction << ": " << message;
    }
}

TEST(VdbIO, MissingGrid) {
    const auto dir = scratchDir("vdbio_nogrid");
    auto other = smallDensity();
    other->setName("surface");
    const std::string path = writeVdb(dir / "f.vdb", {other});
    EXPECT_EQ(path + ": grid 'density': not in the file (grids: surface)", readError(path));
}

TEST(VdbIO, WrongGridType) {
    const auto dir = scratchDir("vdbio_type");
    auto vec = openvdb::Vec3fGrid::create();
    vec->setName("density");
    vec->tree().setValue(openvdb::Coord(0), openvdb::Vec3f(1.0f));
    const std::string path = writeVdb(dir / "f.vdb", {vec});
    EXPECT_EQ(path + ": grid 'density': has type vec3s, expected float", readError(path));
}

TEST(VdbIO, EmptyGrid) {
    const auto dir = scratchDir("vdbio_empty");
    const std::string path = writeVdb(dir / "f.vdb", {emptyFog()});
    EXPECT_EQ(path + ": grid 'density': empty (no active voxels)", readError(path));
    // A frame that says it holds no particles (sph_sim before a source starts) is empty by
    // right and reads as an empty grid; one that claims particles is still refused.
    auto none = emptyFog();
    none->insertMeta("particleCount", openvdb::Int64Metadata(0));
    const std::string noParticles = writeVdb(dir / "none.vdb", {none});
    EXPECT_EQ(0u, sph::surfacing::readFloatGrid(noParticles, "density")->activeVoxelCount());
    auto claims = emptyFog();
    claims->insertMeta("particleCount", openvdb::Int64Metadata(12));
    const std::string claimed = writeVdb(dir / "claims.vdb", {claims});
    EXPECT_EQ(claimed + ": grid 'density': empty (no active voxels)", readError(claimed));
}
