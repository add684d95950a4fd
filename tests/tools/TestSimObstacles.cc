// The obstacles leave sph_sim: their surface beside the frames (one mesh when none moves, one
// a frame when one does, where the motion has it at the frame's time) and a `collision` grid
// in every frame file; --overwrite and --resume treat the meshes like the frames, and a run
// killed and resumed with a moving obstacle writes the same frames and meshes, also with
// sources, sinks and an open face changing the particle count (whose statistics say so).

#include "SimTestSupport.h"

#include <geometry/MeshFile.h>
#include <geometry/TriangleMesh.h>

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <fstream>
#include <cmath>
#include <thread>

using namespace sph::test;

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string numbered(const std::string& stem, int f, const char* suffix) {
    char name[64];
    std::snprintf(name, sizeof name, "%s_%04d%s", stem.c_str(), f, suffix);
    return name;
}

/// The centre of a mesh's bounds.
sph::Vec3 centreOf(const fs::path& mesh) {
    const sph::Box b = sph::geometry::bounds(sph::geometry::readMeshFile(mesh.string()));
    return 0.5f * (b.min + b.max);
}

} // namespace

TEST(SimObstacles, AMovingObstacleIsWrittenWhereItIsEachFrame) {
    const fs::path dir = scratchDir("moving_obstacle");
    const fs::path scene = writeSmallScene(dir, "small", 6, SmallObstacle::Moving);
    const fs::path out = dir / "out";
    const CommandResult r = runSim({scene.string(), "-o", out.string(), "-q", "--no-surface"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_FALSE(fs::exists(out / "small_obstacles.ply"));
    for (int f = 1; f <= 6; ++f) {
        const fs::path mesh = out / numbered("small_obstacles", f, ".ply");
        ASSERT_TRUE(fs::exists(mesh)) << mesh;
        // The sphere's centre: x = 0.2 + 0.03 sin(2 pi 2 t) at t = f / 60.
        const double t = f / 60.0;
        const sph::Vec3 want(float(0.2 + 0.03 * std::sin(2 * kPi * 2 * t)), 0.05f, 0.05f);
        EXPECT_LT((centreOf(mesh) - want).norm(), 1e-4f) << "frame " << f;
        const sph::geometry::TriangleMesh m = sph::geometry::readMeshFile(mesh.string());
        EXPECT_TRUE(sph::geometry::analyse(m).closed());
        EXPECT_NEAR(sph::geometry::signedVolume(m), 4.0 / 3.0 * kPi * 2.7e-5, 0.03 * 1.13e-4);
        // The frame holds the obstacle's level set.
        EXPECT_NE(slurp(out / numbered("small", f, ".vdb")).find("collision"), std::string::npos);
    }
    // A rerun over it is refused and names the meshes; --overwrite with fewer frames leaves
    // none of the longer run's.
    const CommandResult again = runSim({scene.string(), "-o", out.string(), "-q"});
    EXPECT_EQ(again.exitCode, 2);
    EXPECT_NE(again.err.find("obstacle meshes 1-6"), std::string::npos) << again.err;
    ASSERT_EQ(runSim({scene.string(), "-o", out.string(), "-q", "--no-surface", "--overwrite",
                      "--frames", "2"})
                  .exitCode,
              0);
    EXPECT_TRUE(fs::exists(out / "small_obstacles_0002.ply"));
    EXPECT_FALSE(fs::exists(out / "small_obstacles_0003.ply"));
    // --no-collision: meshes, but no level set in the frames.
    const fs::path bare = dir / "bare";
    ASSERT_EQ(runSim({scene.string(), "-o", bare.string(), "-q", "--no-surface", "--frames", "1",
                      "--no-collision"})
                  .exitCode,
              0);
    EXPECT_TRUE(fs::exists(bare / "small_obstacles_0001.ply"));
    EXPECT_EQ(slurp(bare / "small_0001.vdb").find("collision"), std::string::npos);
}

TEST(SimObstacles, AStillObstacleIsOneMeshAndInEveryFrame) {
    const fs::path dir = scratchDir("still_obstacle");
    const fs::path scene = writeSmallScene(dir, "small", 3, SmallObstacle::Still);
    const fs::path out = dir / "out";
    ASSERT_EQ(runSim({scene.string(), "-o", out.string(), "-q", "--no-surface"}).exitCode, 0);
    ASSERT_TRUE(fs::exists(out / "small_obstacles.ply"));
    EXPECT_FALSE(fs::exists(out / "small_obstacles_0001.ply"));
    EXPECT_LT((centreOf(out / "small_obstacles.ply") - sph::Vec3(0.2f, 0.05f, 0.05f)).norm(), 1e-5f);
    for (int f = 1; f <= 3; ++f)
        EXPECT_NE(slurp(out / numbered("small", f, ".vdb")).find("collision"), std::string::npos);
    // Without obstacles there is no mesh and no level set.
    const fs::path plain = dir / "plain";
    const fs::path plainScene = writeSmallScene(dir, "plain", 1);
    ASSERT_EQ(runSim({plainScene.string(), "-o", plain.string(), "-q", "--no-surface"}).exitCode, 0);
    EXPECT_FALSE(fs::exists(plain / "plain_obstacles.ply"));
    EXPECT_EQ(slurp(plain / "plain_0001.vdb").find("collision"), std::string::npos);
}

namespace {

/// Runs @a scene to the end, killed after frame 3 and after frame 7 and resumed each time
/// with the other thread count, and compares its frames and obstacle meshes with a run
/// straight through.
void expectKilledAndResumedRunIsTheSame(const fs::path& dir, const fs::path& scene, int frames) {
    const fs::path ref = dir / "ref", out = dir / "out";
    ASSERT_EQ(runSim({scene.string(), "-o", ref.string(), "-q", "--no-surface"}).exitCode, 0);
    const int kFrames = frames;
    // Killed twice, once after frame 3 and once after frame 7 were written, resumed each time
    // with the other thread count.
    int kills = 0;
    for (int after : {3, 7}) {
        const pid_t pid = startSim({scene.string(), "-o", out.string(), "-q", "--no-surface",
                                    "--resume", "--threads", kills % 2 ? "2" : "1"});
        for (int i = 0; i < 2000 && !fs::exists(out / numbered("small", after, ".vdb")); ++i)
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        ::kill(pid, SIGKILL);
        int status = 0;
        ::waitpid(pid, &status, 0);
        kills += WIFSIGNALED(status);
    }
    const CommandResult last = runSim({scene.string(), "-o", out.string(), "-q", "--no-surface",
                                "--resume", "--threads", "2"});
    ASSERT_EQ(last.exitCode, 0) << last.err;
    EXPECT_GE(kills, 1);
    for (int f = 1; f <= kFrames; ++f) {
        EXPECT_EQ(compareVdbFiles(ref / numbered("small", f, ".vdb"), out / numbered("small", f, ".vdb")),
                  "")
            << "frame " << f;
        const std::string mesh = numbered("small_obstacles", f, ".ply");
        EXPECT_EQ(slurp(ref / mesh), slurp(out / mesh)) << mesh;
    }
}

} // namespace

TEST(SimObstacles, KilledAndResumedWithAMovingObstacleWritesTheSameFramesAndMeshes) {
    const fs::path dir = scratchDir("moving_resume");
    expectKilledAndResumedRunIsTheSame(dir, writeSmallScene(dir, "small", 10, SmallObstacle::Moving),
                                       10);
}

TEST(SimFlow, KilledAndResumedWithSourcesAndSinksWritesTheSameFrames) {
    const fs::path dir = scratchDir("flow_resume");
    expectKilledAndResumedRunIsTheSame(dir, writeFlowScene(dir, "small", 10), 10);
    // The statistics count what came and went, and the particles add up.
    std::ifstream stats(dir / "out" / "small.stats.jsonl");
    long emitted = 0, removed = 0, particles = 0, lines = 0;
    for (std::string line; std::getline(stats, line); ++lines) {
        auto field = [&](const std::string& key) {
            const auto at = line.find("\"" + key + "\":");
            EXPECT_NE(at, std::string::npos) << line;
            return at == std::string::npos ? 0L : std::stol(line.substr(at + key.size() + 3));
        };
        emitted += field("emitted");
        removed += field("removed");
        particles = field("particles");
    }
    EXPECT_EQ(lines, 10);
    EXPECT_GT(emitted, 0);
    EXPECT_GT(removed, 0);
    EXPECT_EQ(particles, 1024 + emitted - removed);
}
