/// @file TestFrameWriter.cc
/// Frame files: round trip of grids and metadata, compression, half floats, atomic writes.

#include "volume/FrameWriter.h"
#include "volume/Points.h"
#include "volume/Rasterize.h"
#include "volume/VdbFile.h"

#include <sph/Version.h>

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <utility>
#include <functional>
#include <iterator>
#include <random>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace sph::volume;

namespace {

/// A fresh directory per test, removed afterwards.
class FrameWriterTest : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        mDir = fs::temp_directory_path() /
               ("sphvdb-volume-" + std::to_string(::getpid()) + "-" + info->name());
        fs::remove_all(mDir);
        fs::create_directories(mDir);

        std::mt19937 rng(21);
        std::uniform_real_distribution<float> u(-0.1f, 0.1f);
        for (int i = 0; i < 2000; ++i) {
            for (int a = 0; a < 3; ++a)
                mPos.push_back(u(rng));
            mVel.insert(mVel.end(), {0.5f, u(rng), -1.0f});
        }
        mView.count = 2000;
        mView.positions = mPos.data();
        mView.velocities = mVel.data();
        mSettings.voxelSize = 0.01f;
        mSettings.supportRadius = 0.04f;
        mSettings.particleMass = 0.008f;
        mSettings.restDensity = 1000.0f;
        mSettings.particleSpacing = 0.02f;
        mMeta.frame = 7;
        mMeta.time = 0.1;
        mMeta.fps = 60.0;
        mMeta.sceneName = "dam break";
        mMeta.isoValue = 0.45f;
    }
    void TearDown() override { fs::remove_all(mDir); }

    std::string file(const std::string& name) const { return (mDir / name).string(); }

    static std::string contents(const std::string& path) {
        std::ifstream is(path, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(is), {});
    }

    /// Only `keep` entries in the directory (no temporaries).
    std::vector<std::string> entries() const {
        std::vector<std::string> names;
        for (const auto& e : fs::directory_iterator(mDir))
            names.push_back(e.path().filename());
        std::sort(names.begin(), names.end());
        return names;
    }

    fs::path mDir;
    std::vector<float> mPos, mVel;
    ParticleView mView;
    RasterSettings mSettings;
    FrameMetadata mMeta;
};

/// A VDB file's metadata and grids.
std::pair<openvdb::MetaMap::Ptr, openvdb::GridPtrVecPtr> readFile(const std::string& path) {
    openvdb::io::File in(path);
    in.open();
    auto result = std::make_pair(in.getMetadata(), in.getGrids());
    in.close();
    return result;
}

std::string ioErrorMessage(const std::function<void()>& f) {
    try {
        f();
    } catch (const IoError& e) {
        return e.what();
    }
    return "no IoError";
}

} // namespace

TEST_F(FrameWriterTest, RoundTripKeepsGridsValuesAndMetadata) {
    const std::string path = file("frame_0007.vdb"), pointsPath = file("points_0007.vdb");
    WriteOptions options;
    options.pointsPath = pointsPath;
    const FrameSummary summary = writeFrame(path, mView, mSettings, mMeta, options);
    EXPECT_TRUE(summary.hasVelocity);
    EXPECT_TRUE(summary.hasSurface);
    EXPECT_TRUE(summary.hasPoints);
    EXPECT_EQ(fs::file_size(path), summary.fileBytes);
    EXPECT_EQ(fs::file_size(pointsPath), summary.pointsFileBytes);
    EXPECT_EQ((std::vector<std::string>{"frame_0007.vdb", "points_0007.vdb"}), entries());

    const auto [fileMeta, grids] = readFile(path);
    // The frame holds no PointDataGrid (readers without one, like Debian's pyopenvdb, could
    // not open it); the points are a file of their own.
    ASSERT_EQ(3u, grids->size());
    EXPECT_FALSE(openvdb::findGridByName(*grids, "points"));
    const auto [pointsFileMeta, pointGrids] = readFile(pointsPath);
    ASSERT_EQ(1u, pointGrids->size());
    auto density =
        openvdb::gridPtrCast<openvdb::FloatGrid>(openvdb::findGridByName(*grids, "density"));
    auto vel = openvdb::gridPtrCast<openvdb::Vec3fGrid>(openvdb::findGridByName(*grids, "vel"));
    auto surface =
        openvdb::gridPtrCast<openvdb::FloatGrid>(openvdb::findGridByName(*grids, "surface"));
    ASSERT_TRUE(density);
    ASSERT_TRUE(vel);
    ASSERT_TRUE(surface);
    auto points = openvdb::findGridByName(*pointGrids, "points");
    ASSERT_TRUE(points);
    EXPECT_TRUE(points->isType<openvdb::points::PointDataGrid>());
    EXPECT_NEAR(0.04, points->voxelSize().x(), 1e-6); // 2 particle spacings
    EXPECT_EQ(openvdb::GRID_LEVEL_SET, surface->getGridClass());
    EXPECT_NEAR(0.03f, surface->background(), 1e-6f);
    EXPECT_EQ(openvdb::GRID_FOG_VOLUME, density->getGridClass());
    EXPECT_EQ(openvdb::VEC_CONTRAVARIANT_RELATIVE, vel->getVectorType());
    EXPECT_EQ(summary.activeVoxels, density->activeVoxelCount());
    EXPECT_TRUE(vel->tree().hasSameTopology(density->tree()));
    EXPECT_NEAR(0.01, density->voxelSize().x(), 1e-9);

    // Values survive at full precision.
    const RasterGrids ref = rasterize(mView, mSettings);
    for (auto it = ref.density->cbeginValueOn(); it; ++it) {
        ASSERT_EQ(*it, density->tree().getValue(it.getCoord()));
    }
    for (auto it = ref.vel->cbeginValueOn(); it; ++it) {
        ASSERT_EQ(*it, vel->tree().getValue(it.getCoord()));
    }

    for (const openvdb::MetaMap* m :
         {fileMeta.get(), static_cast<openvdb::MetaMap*>(density.get()),
          static_cast<openvdb::MetaMap*>(vel.get()), static_cast<openvdb::MetaMap*>(surface.get()),
          static_cast<openvdb::MetaMap*>(points.get()), pointsFileMeta.get()}) {
        EXPECT_EQ(7, m->metaValue<openvdb::Int32>("frame"));
        EXPECT_EQ(0.1, m->metaValue<double>("time"));
        EXPECT_EQ(60.0, m->metaValue<double>("fps"));
        EXPECT_EQ("dam break", m->metaValue<std::string>("sceneName"));
        EXPECT_EQ(0.01f, m->metaValue<float>("voxelSize"));
        EXPECT_EQ(0.04f, m->metaValue<float>("supportRadius"));
        EXPECT_EQ(0.008f, m->metaValue<float>("particleMass"));
        EXPECT_EQ(1000.0f, m->metaValue<float>("restDensity"));
        EXPECT_EQ(0.02f, m->metaValue<float>("particleSpacing"));
        EXPECT_EQ(2000, m->metaValue<openvdb::Int64>("particleCount"));
        EXPECT_EQ(0.45f, m->metaValue<float>("isoValue"));
        EXPECT_EQ("isotropic", m->metaValue<std::string>("surfaceKernel"));
        EXPECT_EQ("poly6", m->metaValue<std::string>("densityKernel"));
        EXPECT_EQ("m", m->metaValue<std::string>("lengthUnit"));
        EXPECT_EQ("s", m->metaValue<std::string>("timeUnit"));
        EXPECT_EQ(sph::kCreator, m->metaValue<std::string>("creator"));
    }
    // OpenVDB records on read how each grid was compressed.
    const std::string compression = density->metaValue<std::string>("file_compression");
    EXPECT_EQ(openvdb::io::Archive::hasBloscCompression() ? "blosc + active values"
                                                          : "zip + active values",
              compression);
    EXPECT_FALSE(density->saveFloatAsHalf());
}

TEST_F(FrameWriterTest, HalfFloatsMakeTheFileSmallerAndStayClose) {
    const std::string full = file("full.vdb"), half = file("half.vdb");
    WriteOptions options;
    options.surface = false; // density and vel: half the float payload
    writeFrame(full, mView, mSettings, mMeta, options);
    options.half = true;
    writeFrame(half, mView, mSettings, mMeta, options);
    EXPECT_LT(fs::file_size(half), fs::file_size(full) * 3 / 4);
    // With the surface too it is still smaller.
    writeFrame(full, mView, mSettings, mMeta);
    options.surface = true;
    writeFrame(half, mView, mSettings, mMeta, options);
    EXPECT_LT(fs::file_size(half), fs::file_size(full) * 9 / 10);

    openvdb::io::File in(half);
    in.open();
    auto density = openvdb::gridPtrCast<openvdb::FloatGrid>(in.readGrid("density"));
    in.close();
    EXPECT_TRUE(density->saveFloatAsHalf());
    const auto ref = rasterizeDensity(mView, mSettings);
    for (auto it = ref->cbeginValueOn(); it; ++it) {
        ASSERT_NEAR(*it, density->tree().getValue(it.getCoord()), 1e-3f * *it + 1e-7f);
    }
}

TEST_F(FrameWriterTest, VelocityGridOnlyWhenGivenAndWanted) {
    ParticleView still = mView;
    still.velocities = nullptr;
    EXPECT_FALSE(writeFrame(file("a.vdb"), still, mSettings, mMeta).hasVelocity);
    WriteOptions densityOnly;
    densityOnly.velocity = false;
    densityOnly.surface = false;
    const FrameSummary summary = writeFrame(file("b.vdb"), mView, mSettings, mMeta, densityOnly);
    EXPECT_FALSE(summary.hasVelocity);
    EXPECT_FALSE(summary.hasSurface);
    openvdb::io::File in(file("b.vdb"));
    in.open();
    EXPECT_TRUE(in.hasGrid("density"));
    EXPECT_FALSE(in.hasGrid("vel"));
    EXPECT_FALSE(in.hasGrid("surface"));
    EXPECT_FALSE(in.hasGrid("points"));
    in.close();
}

TEST_F(FrameWriterTest, MissingDirectoryThrowsIoErrorNamingThePath) {
    const std::string path = file("no/such/dir/frame_0001.vdb");
    const std::string msg = ioErrorMessage([&] { writeFrame(path, mView, mSettings, mMeta); });
    EXPECT_EQ(0u, msg.find(path + ": ")) << msg;
    EXPECT_NE(std::string::npos, msg.find("No such file or directory")) << msg;
    EXPECT_TRUE(entries().empty());
}

TEST_F(FrameWriterTest, ParentThatIsAFileThrowsIoErrorAndLeavesNothing) {
    std::ofstream(file("plain")) << "not a directory";
    const std::string path = file("plain/frame_0001.vdb");
    const std::string msg = ioErrorMessage([&] { writeFrame(path, mView, mSettings, mMeta); });
    EXPECT_EQ(0u, msg.find(path + ": ")) << msg;
    EXPECT_NE(std::string::npos, msg.find("Not a directory")) << msg;
    EXPECT_EQ(std::vector<std::string>{"plain"}, entries());
    EXPECT_EQ("not a directory", contents(file("plain")));
}

TEST_F(FrameWriterTest, FullDiskThrowsIoErrorAndKeepsTheEarlierFile) {
    if (!fs::exists("/dev/full"))
        GTEST_FAIL() << "/dev/full is needed for this test";
    const std::string path = file("frame_0001.vdb");
    writeFrame(path, mView, mSettings, mMeta);
    const std::string before = contents(path);
    // The temporary name resolves to /dev/full, so every write fails with ENOSPC.
    fs::create_symlink("/dev/full", temporaryPath(path));
    const std::string msg = ioErrorMessage([&] { writeFrame(path, mView, mSettings, mMeta); });
    EXPECT_EQ(0u, msg.find(path + ": ")) << msg;
    EXPECT_NE(std::string::npos, msg.find("No space left on device")) << msg;
    EXPECT_EQ(std::vector<std::string>{"frame_0001.vdb"}, entries()); // symlink removed
    EXPECT_EQ(before, contents(path));
}

TEST_F(FrameWriterTest, RewritingReplacesTheFileAtomically) {
    const std::string path = file("frame_0001.vdb");
    writeFrame(path, mView, mSettings, mMeta);
    mMeta.frame = 2;
    writeFrame(path, mView, mSettings, mMeta);
    EXPECT_EQ(std::vector<std::string>{"frame_0001.vdb"}, entries());
    openvdb::io::File in(path);
    in.open();
    EXPECT_EQ(2, in.getMetadata()->metaValue<openvdb::Int32>("frame"));
    in.close();
}

TEST_F(FrameWriterTest, BadParticlesThrowRasterErrorAndWriteNothing) {
    mPos[4] = NAN;
    EXPECT_THROW(writeFrame(file("x.vdb"), mView, mSettings, mMeta), RasterError);
    EXPECT_TRUE(entries().empty());
}

TEST_F(FrameWriterTest, BadIsoValueThrowsRasterErrorOnlyWhenTheSurfaceIsWanted) {
    mMeta.isoValue = -1.0f;
    EXPECT_THROW(writeFrame(file("x.vdb"), mView, mSettings, mMeta), RasterError);
    EXPECT_TRUE(entries().empty());
    WriteOptions noSurface;
    noSurface.surface = false;
    EXPECT_NO_THROW(writeFrame(file("x.vdb"), mView, mSettings, mMeta, noSurface));
}

TEST_F(FrameWriterTest, NoParticlesGiveEmptyGridsAndAnEmptySurface) {
    const FrameSummary summary = writeFrame(file("empty.vdb"), ParticleView{}, mSettings, mMeta);
    EXPECT_EQ(0u, summary.activeVoxels);
    openvdb::io::File in(file("empty.vdb"));
    in.open();
    const auto surface = in.readGrid("surface");
    in.close();
    EXPECT_EQ(openvdb::GRID_LEVEL_SET, surface->getGridClass());
    EXPECT_EQ(0u, surface->activeVoxelCount());
}

TEST_F(FrameWriterTest, PointsFileThatCannotBeWrittenLeavesNoFrame) {
    // The points go first: when their file fails, the frame is not written either, so a frame
    // on disk always has its points.
    WriteOptions options;
    options.pointsPath = file("no/such/dir/points_0001.vdb");
    const std::string frame = file("frame_0001.vdb");
    const std::string msg =
        ioErrorMessage([&] { writeFrame(frame, mView, mSettings, mMeta, options); });
    EXPECT_NE(std::string::npos, msg.find(options.pointsPath)) << msg;
    EXPECT_FALSE(fs::exists(frame));
    EXPECT_TRUE(entries().empty());
}
