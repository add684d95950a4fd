// sph_surface writing into a disk too small for all its meshes and into a read-only folder,
// as a user runs it: a non-zero exit, an error naming the mesh and the reason, every mesh
// written before whole (the same bytes and faces as on a normal disk), no temporary left.
// The small disk is a tmpfs in a private mount namespace or the faultfs shim, each test once
// with each (tests/support/in_small_tmpfs.sh).
#include <Commands.h>
#include <Files.h>
#include <SmallTmpfs.h>

#include <surfacing/AnalyticGrids.h>

#include <assimp/Importer.hpp>
#include <assimp/scene.h>
#include <gtest/gtest.h>

#include <cstdio>

#ifndef SPH_SURFACE_EXE
#error "SPH_SURFACE_EXE must name the sph_surface executable"
#endif

using namespace sph::surfacing;
using sph::test::fileContents;
using sph::test::inSmallTmpfs;
using sph::test::quote;
using sph::test::scratchDir;
using sph::test::SmallDisk;
using sph::test::tmpfsPages;
namespace fs = std::filesystem;

namespace {

constexpr int kFrames = 8;

/// Exit status of @a command (a shell line), its stderr in @a err.
int run(const std::string& command, std::string* err) {
    const sph::test::CommandResult r = sph::test::runShell(command);
    *err = r.err;
    return r.exitCode;
}

/// `sph_surface FRAMES... -o OUT --format FORMAT --threads 1` (one thread: frames in order).
std::string surfaceCommand(const fs::path& frames, const fs::path& out, const std::string& format) {
    std::string cmd = quote(SPH_SURFACE_EXE);
    for (int k = 1; k <= kFrames; ++k) {
        char name[32];
        std::snprintf(name, sizeof name, "/drop_%04d.vdb", k);
        cmd += " " + quote(frames.string() + name);
    }
    return cmd + " -o " + quote(out.string()) + " --format " + format + " --threads 1";
}

/// kFrames fog spheres, growing (so that each mesh is a little larger than the one before).
fs::path writeFrames(const fs::path& dir) {
    const fs::path frames = dir / "frames";
    fs::create_directories(frames);
    for (int k = 1; k <= kFrames; ++k) {
        analytic::FogSettings settings;
        settings.voxelSize = 0.1;
        auto grid = analytic::makeFogSphere(openvdb::Vec3d(0.0), 0.5 + 0.04 * k, settings);
        char name[32];
        std::snprintf(name, sizeof name, "drop_%04d.vdb", k);
        openvdb::io::File((frames / name).string()).write({grid});
    }
    return frames;
}

std::size_t faces(const fs::path& mesh) {
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFile(mesh.string(), 0);
    if (!scene || scene->mNumMeshes != 1)
        return 0;
    return scene->mMeshes[0]->mNumFaces;
}

/// A mesh format and a way to make the small disk.
class OutputFailures : public ::testing::TestWithParam<std::tuple<std::string, SmallDisk>> {
  protected:
    void SetUp() override {
        if (const std::string why = sph::test::smallDiskUnavailable(disk()); !why.empty())
            GTEST_SKIP() << why;
    }
    std::string format() const { return std::get<0>(GetParam()); }
    SmallDisk disk() const { return std::get<1>(GetParam()); }
    std::string tag() const { return format() + "_" + sph::test::smallDiskName(disk()); }
};

} // namespace

TEST_P(OutputFailures, AFullDiskNamesTheMeshAndKeepsEveryEarlierOneWhole) {
    const std::string format = this->format();
    const fs::path dir = scratchDir("full_" + tag());
    const fs::path frames = writeFrames(dir);
    std::string err;
    ASSERT_EQ(0, run(surfaceCommand(frames, dir / "ref", format), &err)) << err;
    const auto reference = fileContents(dir / "ref");
    ASSERT_EQ(std::size_t(kFrames), reference.size());
    const std::size_t total = tmpfsPages(reference);
    ASSERT_GT(tmpfsPages(reference.begin()->second.size()), 2u) << "meshes too small for the test";

    // Room for about half of the meshes.
    fs::create_directories(dir / "setup");
    const fs::path mount = dir / "mnt", result = dir / "result";
    const int status =
        run(inSmallTmpfs(disk(), std::to_string(total / 2 * 4) + "k", mount, result, dir / "setup",
                         surfaceCommand(frames, mount / "out", format)),
            &err);
    EXPECT_EQ(2, status) << err; // some frames failed
    const auto written = fileContents(result / "out");
    for (const auto& [name, bytes] : written)
        EXPECT_EQ(1u, reference.count(name)) << "left behind: " << name;
    ASSERT_GE(written.size(), 1u) << err;
    ASSERT_LT(written.size(), reference.size()) << err;
    for (int k = 1; k <= kFrames; ++k) {
        char name[32];
        std::snprintf(name, sizeof name, "drop_%04d.%s", k, format.c_str());
        if (k <= int(written.size())) {
            // Written in order, each one whole.
            ASSERT_EQ(1u, written.count(name)) << name;
            EXPECT_TRUE(written.at(name) == reference.at(name)) << name;
            EXPECT_EQ(faces(dir / "ref" / name), faces(result / "out" / name)) << name;
            EXPECT_GT(faces(result / "out" / name), 500u) << name;
        } else {
            // Named with the reason; nothing of it left (the names above are all finals).
            EXPECT_NE(std::string::npos,
                      err.find((mount / "out" / name).string() + ": cannot write " +
                               std::to_string(reference.at(name).size()) +
                               " bytes: No space left on device"))
                << name << "\n"
                << err;
        }
    }
}

TEST_P(OutputFailures, AReadOnlyFolderIsAClearErrorAndChangesNothing) {
    const std::string format = this->format();
    const fs::path dir = scratchDir("readonly_" + tag());
    const fs::path frames = writeFrames(dir);
    std::string err;
    // An earlier run's meshes are there; a second run into the read-only folder must fail
    // without touching them.
    ASSERT_EQ(0, run(surfaceCommand(frames, dir / "setup/out", format), &err)) << err;
    const auto before = fileContents(dir / "setup/out");
    ASSERT_EQ(std::size_t(kFrames), before.size());
    const fs::path mount = dir / "mnt", result = dir / "result";
    const int status = run(inSmallTmpfs(disk(), "ro", mount, result, dir / "setup",
                                        surfaceCommand(frames, mount / "out", format)),
                           &err);
    EXPECT_EQ(2, status) << err;
    for (int k = 1; k <= kFrames; ++k) {
        char name[32];
        std::snprintf(name, sizeof name, "drop_%04d.%s", k, format.c_str());
        const std::string path = (mount / "out" / name).string();
        EXPECT_NE(std::string::npos, err.find(path + ": cannot create ")) << name << "\n" << err;
    }
    EXPECT_NE(std::string::npos, err.find(": Read-only file system\n")) << err;
    EXPECT_TRUE(fileContents(result / "out") == before);

    // A folder that does not exist yet cannot be made there either: said so, nothing made.
    const int missing = run(inSmallTmpfs(disk(), "ro", mount, dir / "result2", dir / "setup",
                                         surfaceCommand(frames, mount / "new", format)),
                            &err);
    EXPECT_EQ(1, missing) << err;
    EXPECT_NE(std::string::npos,
              err.find((mount / "new").string() +
                       ": cannot create the output directory: Read-only file system"))
        << err;
    EXPECT_FALSE(fs::exists(dir / "result2/new"));
}

INSTANTIATE_TEST_SUITE_P(
    Formats, OutputFailures,
    ::testing::Combine(::testing::Values("ply", "obj"),
                       ::testing::ValuesIn(sph::test::kSmallDisks)),
    [](const auto& param) {
        return std::get<0>(param.param) + "_" + sph::test::smallDiskName(std::get<1>(param.param));
    });
