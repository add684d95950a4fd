// sph_sim's output folder: never two runs mixed (refuse, --overwrite, a lock), a full disk or
// a read-only folder stops the run with a clear error and loses nothing, and an unstable
// scene stops with the check that failed while the last good frame and state stay usable.

#include "SimTestSupport.h"

#include <SimRun.h>
#include <solver/SceneReader.h>

#include <openvdb/openvdb.h>

#include <SmallTmpfs.h>

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

using namespace sph::test;

namespace {

/// A scratch folder for a run on a small tmpfs: the scene (@a frames frames) and setup/, which
/// the tmpfs at mnt/ starts with (a copy of the scene as small.json); result/ gets what it held.
struct TmpfsRun {
    fs::path dir, scene, setup, mount, result;
    SmallDisk disk = SmallDisk::Tmpfs;
};

/// A TmpfsRun in the scratch folder @a name.
TmpfsRun prepareTmpfsRun(const std::string& name, int frames, SmallDisk disk) {
    TmpfsRun run;
    run.disk = disk;
    run.dir = scratchDir(name + "_" + smallDiskName(disk));
    run.scene = writeSmallScene(run.dir, "small", frames);
    run.setup = run.dir / "setup";
    run.mount = run.dir / "mnt";
    run.result = run.dir / "result";
    fs::create_directories(run.setup);
    fs::copy(run.scene, run.setup / "small.json");
    return run;
}

/// Runs `sph_sim mnt/small.json -q OPTIONS -o mnt/out` on the tmpfs of @a run, of @a size
/// ("ro": read-only), and returns its exit status; sph_sim's stderr goes to @a err.
int runInTmpfs(const TmpfsRun& run, const std::string& size, const std::string& options,
               std::string* err) {
    const std::string sim = quote(SPH_SIM_EXE) + " " + quote((run.mount / "small.json").string()) +
                            " -q " + options + " -o " + quote((run.mount / "out").string());
    const CommandResult r = runShell(inSmallTmpfs(run.disk, size, run.mount, run.result, run.setup, sim));
    *err = r.err;
    return r.exitCode;
}

/// The small-disk cases, once with each way to make the small disk.
class SimOutputsOnASmallDisk : public ::testing::TestWithParam<SmallDisk> {
  protected:
    void SetUp() override {
        if (const std::string why = smallDiskUnavailable(GetParam()); !why.empty())
            GTEST_SKIP() << why;
    }
};

} // namespace

TEST(SimOutputs, ARunOverAnExistingRunIsRefusedUntouched) {
    const fs::path dir = scratchDir("refuse");
    const fs::path scene = writeSmallScene(dir, "small", 3);
    const fs::path out = dir / "out";
    ASSERT_EQ(runSim({scene.string(), "-o", out.string(), "-q"}).exitCode, 0);
    const auto before = listFiles(out);
    const std::string frame2 = slurp(out / "small_0002.vdb");
    const CommandResult r = runSim({scene.string(), "-o", out.string(), "-q"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("already holds frames 1-3, points 1-3, restart states 2-3, small.stats.jsonl of small"),
              std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--resume"), std::string::npos);
    EXPECT_NE(r.err.find("--overwrite"), std::string::npos);
    EXPECT_EQ(listFiles(out), before);
    EXPECT_EQ(slurp(out / "small_0002.vdb"), frame2);
    // Another scene's outputs in the same folder are not this run's business.
    const fs::path other = writeSmallScene(dir, "small_other", 2);
    EXPECT_EQ(runSim({other.string(), "-o", out.string(), "-q"}).exitCode, 0);
}

TEST(SimOutputs, OverwriteStartsAgainWithoutLeftovers) {
    const fs::path dir = scratchDir("overwrite");
    const fs::path scene = writeSmallScene(dir, "small", 4);
    const fs::path out = dir / "out";
    ASSERT_EQ(runSim({scene.string(), "-o", out.string(), "-q"}).exitCode, 0);
    // A shorter run with --overwrite leaves no frame of the longer one behind.
    const CommandResult r = runSim({scene.string(), "-o", out.string(), "-q", "--overwrite", "--frames", "2"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(listFiles(out), (std::vector<std::string>{".small.lock", "points",
                                                        "small.stats.jsonl",
                                                        "small_0001.state", "small_0001.vdb",
                                                        "small_0002.state", "small_0002.vdb"}));
    EXPECT_EQ(listFiles(out / "points"),
              (std::vector<std::string>{"small_0001.vdb", "small_0002.vdb"}));
    EXPECT_NE(runSim({scene.string(), "-o", out.string(), "--resume", "--overwrite"}).exitCode, 0);
}

TEST(SimOutputs, TwoRunsCannotWriteOneFolderAtOnce) {
    const fs::path dir = scratchDir("lock");
    const fs::path scene = writeSmallScene(dir, "small", 400);
    const fs::path out = dir / "out";
    const pid_t first = startSim({scene.string(), "-o", out.string(), "-q"});
    // Wait until the first run holds the lock (its first frame exists).
    for (int i = 0; i < 200 && !fs::exists(out / "small_0001.vdb"); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(25));
    const CommandResult second = runSim({scene.string(), "-o", out.string(), "-q", "--resume"});
    ::kill(first, SIGKILL);
    ::waitpid(first, nullptr, 0);
    EXPECT_EQ(second.exitCode, 1);
    EXPECT_NE(second.err.find("another sph_sim is writing small there"), std::string::npos)
        << second.err;
}

TEST_P(SimOutputsOnASmallDisk, AFullDiskStopsTheRunAndLosesNothing) {
    const TmpfsRun run = prepareTmpfsRun("full", 40, GetParam());
    std::string err;
    // 1.5 MB holds a few frames of this scene (with their states), not forty.
    const int status = runInTmpfs(run, "1500k", "--no-surface", &err);
    EXPECT_EQ(status, 1) << err;
    EXPECT_NE(err.find("No space left on device"), std::string::npos) << err;
    EXPECT_NE(err.find("/out/small_00"), std::string::npos) << err; // names the file
    const fs::path out = run.result / "out";
    const auto files = listFiles(out);
    for (const std::string& name : files) EXPECT_EQ(name.find(".tmp."), std::string::npos) << name;
    ASSERT_TRUE(fs::exists(out / "small_0001.vdb"));
    ASSERT_FALSE(fs::exists(out / "small_0040.vdb"));
    // What was written is whole: resuming elsewhere from it finishes the run, and its frames
    // equal an uninterrupted run's.
    const fs::path resumed = run.dir / "resumed";
    fs::copy(out, resumed);
    const CommandResult r = runSim({run.scene.string(), "-o", resumed.string(), "-q", "--no-surface",
                             "--resume", "--frames", "12"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const fs::path ref = run.dir / "ref";
    ASSERT_EQ(
        runSim({run.scene.string(), "-o", ref.string(), "-q", "--no-surface", "--frames", "12"})
            .exitCode,
        0);
    for (int f = 1; f <= 12; ++f) {
        char name[32];
        std::snprintf(name, sizeof name, "small_%04d.vdb", f);
        EXPECT_EQ(compareVdbFiles(ref / name, resumed / name), "") << name;
    }
}

TEST_P(SimOutputsOnASmallDisk, AReadOnlyFolderIsAClearErrorAndLosesNothing) {
    const TmpfsRun run = prepareTmpfsRun("readonly", 6, GetParam());
    ASSERT_EQ(
        runSim({run.scene.string(), "-o", (run.setup / "out").string(), "-q", "--frames", "3"})
            .exitCode,
        0);
    const auto before = listFiles(run.setup / "out");
    std::string err;
    const int status = runInTmpfs(run, "ro", "--resume", &err);
    EXPECT_EQ(status, 1) << err;
    EXPECT_NE(err.find("Read-only file system"), std::string::npos) << err;
    EXPECT_NE(err.find("/mnt/out"), std::string::npos) << err;
    EXPECT_EQ(listFiles(run.result / "out"), before);
    for (const std::string& name : before)
        EXPECT_EQ(slurp(run.result / "out" / name), slurp(run.setup / "out" / name)) << name;
}

INSTANTIATE_TEST_SUITE_P(Disks, SimOutputsOnASmallDisk, ::testing::ValuesIn(kSmallDisks),
                         [](const auto& param) { return smallDiskName(param.param); });

TEST(SimOutputs, AnUnstableSceneStopsWithTheCheckAndKeepsTheLastGoodFrame) {
    const fs::path dir = scratchDir("unstable");
    const fs::path scene = writeSmallScene(dir, "small", 30);
    const fs::path out = dir / "out";
    // A speed of sound below the free-fall speed the column reaches (2 m/s): the weakly
    // compressible model breaks down after a few frames (measured: in frame 5).
    const CommandResult r = runSim({scene.string(), "-o", out.string(), "-q", "--set",
                          "fluid.speedOfSound=1"});
    EXPECT_EQ(r.exitCode, 3) << r.err;
    EXPECT_NE(r.err.find("simulation unstable: frame "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(" s: "), std::string::npos) << r.err;              // the time
    EXPECT_NE(r.err.find("particles"), std::string::npos) << r.err;         // how many
    EXPECT_NE(r.err.find("try a smaller time.timeStepScale"), std::string::npos) << r.err;
    const auto files = listFiles(out);
    ASSERT_FALSE(files.empty());
    // The last frame written has its restart state, from which a resume picks up.
    {
        int lastFrame = 0, lastState = 0;
        for (const std::string& f : files) {
            if (f.size() == 14 && f.rfind(".vdb") == 10) lastFrame = std::max(lastFrame, std::atoi(f.c_str() + 6));
            if (f.size() == 16 && f.rfind(".state") == 10) lastState = std::max(lastState, std::atoi(f.c_str() + 6));
        }
        EXPECT_GT(lastFrame, 0);
        EXPECT_EQ(lastState, lastFrame);
        EXPECT_LT(lastFrame, 30);
    }
}

// The frames' density grid is rasterised with the run's density kernel (kernel.type), and
// the frame says which (issue 13): frameRasterSettings() for each kernel, and a frame of a
// cubic-spline run read back.
TEST(SimOutputs, TheDensityGridIsRasterisedWithTheRunsKernel) {
    const std::pair<sph::KernelType, sph::volume::DensityKernel> kernels[] = {
        {sph::KernelType::Mueller2003, sph::volume::DensityKernel::Poly6},
        {sph::KernelType::CubicSpline, sph::volume::DensityKernel::CubicSpline},
        {sph::KernelType::WendlandC2, sph::volume::DensityKernel::WendlandC2}};
    const fs::path dir = scratchDir("density_kernel");
    const fs::path scene = writeSmallScene(dir, "small", 1);
    for (const auto& [type, shape] : kernels) {
        sph::Scene s = sph::readScene(scene.string(), {});
        s.kernelType = type;
        const sph::Simulation sim(s);
        EXPECT_EQ(shape, sph::tools::frameRasterSettings(s, sim).densityKernel)
            << sph::kernelName(type);
    }
    const CommandResult r = runSim({scene.string(), "-o", (dir / "out").string(), "-q", "--no-surface",
                             "--set", "kernel.type=cubicSpline"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    openvdb::initialize();
    openvdb::io::File file((dir / "out" / "small_0001.vdb").string());
    file.open();
    const openvdb::GridBase::Ptr density = file.readGrid("density");
    EXPECT_EQ("cubicSpline", density->metaValue<std::string>("densityKernel"));
}
