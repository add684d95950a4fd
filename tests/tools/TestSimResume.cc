// sph_sim --resume: a run killed with kill -9 at arbitrary moments and resumed each time
// produces frames bit-identical to an uninterrupted run (tools/sph_sim/SimRun, RunStart,
// RunFolder, solver/Checkpoint).

#include "SimTestSupport.h"

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <random>
#include <thread>

using namespace sph::test;

namespace {

constexpr int kFrames = 12;

/// The uninterrupted reference run with every grid (the kill test) or without the `surface`
/// level set (the slowest grid; the other tests, to keep them quick), made once.
const fs::path& referenceRun(bool surface = false) {
    static fs::path made[2];
    fs::path& dir = made[surface];
    if (dir.empty()) {
        const fs::path d = scratchDir(surface ? "reference_surface" : "reference");
        const fs::path scene = writeSmallScene(d, "small", kFrames);
        std::vector<std::string> args = {scene.string(), "-o", (d / "out").string(), "-q",
                                         "--threads", "2"};
        if (!surface) args.push_back("--no-surface");
        const CommandResult r = runSim(args);
        if (r.exitCode != 0) ADD_FAILURE() << "reference run failed: " << r.err;
        dir = d / "out";
    }
    return dir;
}

std::string frameName(int f) {
    char name[32];
    std::snprintf(name, sizeof name, "small_%04d.vdb", f);
    return name;
}

void expectSameFrames(const fs::path& run, int from, int to, bool surface = false) {
    for (int f = from; f <= to; ++f)
        EXPECT_EQ(compareVdbFiles(referenceRun(surface) / frameName(f), run / frameName(f)), "")
            << "frame " << f;
}

std::vector<int> statsFrames(const fs::path& file) {
    std::vector<int> frames;
    std::istringstream in(slurp(file));
    std::string line;
    while (std::getline(in, line)) frames.push_back(std::atoi(line.c_str() + 9)); // {"frame":N
    return frames;
}

} // namespace

TEST(SimResume, KilledAtRandomMomentsAndResumedMatchesAnUninterruptedRun) {
    const fs::path& ref = referenceRun(true);
    ASSERT_TRUE(fs::exists(ref / frameName(kFrames)));
    // How long an uninterrupted run takes, to spread the kills over it.
    const fs::path timing = scratchDir("timing");
    const fs::path timingScene = writeSmallScene(timing, "small", kFrames);
    const auto t0 = std::chrono::steady_clock::now();
    ASSERT_EQ(runSim({timingScene.string(), "-o", (timing / "out").string(), "-q"}).exitCode, 0);
    const double full = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    const fs::path dir = scratchDir("killed");
    const fs::path scene = writeSmallScene(dir, "small", kFrames);
    const fs::path out = dir / "out";
    std::mt19937 rng(20261215);
    std::uniform_real_distribution<double> when(0.05 * full, 0.6 * full);
    int kills = 0, attempts = 0;
    bool finished = false;
    while (!finished && attempts < 60) {
        ++attempts;
        // Alternate the thread count: the frames must not depend on it either.
        const std::string threads = attempts % 2 ? "1" : "2";
        const pid_t pid = startSim({scene.string(), "-o", out.string(), "-q", "--resume",
                                    "--threads", threads});
        std::this_thread::sleep_for(std::chrono::duration<double>(when(rng)));
        int status = 0;
        if (::waitpid(pid, &status, WNOHANG) == pid) {
            ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "status " << status;
            finished = true;
            break;
        }
        ::kill(pid, SIGKILL);
        ::waitpid(pid, &status, 0);
        if (WIFSIGNALED(status)) {
            ++kills;
        } else {
            ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "status " << status;
            finished = true;
        }
    }
    if (!finished) {
        const CommandResult last = runSim({scene.string(), "-o", out.string(), "-q", "--resume"});
        ASSERT_EQ(last.exitCode, 0) << last.err;
    }
    EXPECT_GE(kills, 3) << "the run was hardly interrupted; the test proves little";
    std::printf("killed %d times in %d starts\n", kills, attempts);
    expectSameFrames(out, 1, kFrames, true);
    EXPECT_EQ(statsFrames(out / "small.stats.jsonl"),
              statsFrames(ref / "small.stats.jsonl")); // frames 1..N once each, in order
    // No temporaries of the killed runs are left, and only the newest two states are kept.
    for (const std::string& name : listFiles(out)) EXPECT_EQ(name.find(".tmp."), std::string::npos) << name;
    EXPECT_TRUE(fs::exists(out / "small_0012.state"));
    EXPECT_TRUE(fs::exists(out / "small_0011.state"));
    EXPECT_FALSE(fs::exists(out / "small_0010.state"));

    // Resuming a complete run does nothing and says so.
    const CommandResult again = runSim({scene.string(), "-o", out.string(), "--resume"});
    EXPECT_EQ(again.exitCode, 0);
    EXPECT_NE(again.out.find("nothing to do"), std::string::npos) << again.out;
}

TEST(SimResume, ExtendingARunWithMoreFramesContinuesIt) {
    const fs::path dir = scratchDir("extend");
    const fs::path scene = writeSmallScene(dir, "small", kFrames);
    const fs::path out = dir / "out";
    ASSERT_EQ(runSim({scene.string(), "-o", out.string(), "-q", "--no-surface", "--frames", "6"}).exitCode, 0);
    const CommandResult r = runSim({scene.string(), "-o", out.string(), "-q", "--no-surface", "--resume"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    expectSameFrames(out, 1, kFrames);
}

TEST(SimResume, ACorruptNewestStateFallsBackToTheOlderOne) {
    const fs::path dir = scratchDir("corrupt");
    const fs::path scene = writeSmallScene(dir, "small", kFrames);
    const fs::path out = dir / "out";
    ASSERT_EQ(runSim({scene.string(), "-o", out.string(), "-q", "--no-surface", "--frames", "6"}).exitCode, 0);
    {   // flip one bit in the middle of the newest state
        const fs::path state = out / "small_0006.state";
        std::string bytes = slurp(state);
        ASSERT_GT(bytes.size(), 1000u);
        bytes[bytes.size() / 2] ^= 0x10;
        std::ofstream(state, std::ios::binary | std::ios::trunc) << bytes;
    }
    const CommandResult r = runSim({scene.string(), "-o", out.string(), "-q", "--no-surface", "--resume"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("small_0006.state: corrupt restart state: checksum mismatch"),
              std::string::npos) << r.err;
    expectSameFrames(out, 1, kFrames);
}

TEST(SimResume, NoValidStateIsRefusedAndNothingIsDeleted) {
    const fs::path dir = scratchDir("nostate");
    const fs::path scene = writeSmallScene(dir, "small", kFrames);
    const fs::path out = dir / "out";
    ASSERT_EQ(runSim({scene.string(), "-o", out.string(), "-q", "--frames", "3",
                      "--checkpoint-every", "0"}).exitCode, 0);
    const auto before = listFiles(out);
    const CommandResult r = runSim({scene.string(), "-o", out.string(), "-q", "--resume"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("no valid restart state"), std::string::npos) << r.err;
    EXPECT_EQ(listFiles(out), before);
}

// A kill after the first frame's files and before its restart state (found by the kill
// test above, about one start in eight) leaves frame 1 without a state: --resume starts
// again, since there is nothing it could keep.
TEST(SimResume, KilledBeforeTheFirstRestartStateStartsAgain) {
    const fs::path dir = scratchDir("firststate");
    const fs::path scene = writeSmallScene(dir, "small", kFrames);
    const fs::path out = dir / "out";
    ASSERT_EQ(runSim({scene.string(), "-o", out.string(), "-q", "--no-surface", "--frames", "1"})
                  .exitCode, 0);
    ASSERT_TRUE(fs::remove(out / "small_0001.state"));
    const CommandResult r = runSim({scene.string(), "-o", out.string(), "--no-surface", "--resume"});
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("stopped before its first restart state; starting at frame 1"),
              std::string::npos) << r.err;
    expectSameFrames(out, 1, kFrames);
    // With restart states every 2 frames, frames 1 and 2 without one are the same case; frame
    // 3 without one is not (a state should have come before it) and is refused.
    fs::remove_all(out);
    ASSERT_EQ(runSim({scene.string(), "-o", out.string(), "-q", "--no-surface", "--frames", "3",
                      "--checkpoint-every", "0"}).exitCode, 0);
    EXPECT_EQ(runSim({scene.string(), "-o", out.string(), "-q", "--no-surface", "--resume",
                      "--checkpoint-every", "2"}).exitCode, 2);
    ASSERT_TRUE(fs::remove(out / frameName(3)));
    ASSERT_TRUE(fs::remove(out / "points" / frameName(3)));
    const CommandResult two = runSim({scene.string(), "-o", out.string(), "-q", "--no-surface",
                               "--resume", "--checkpoint-every", "2"});
    EXPECT_EQ(two.exitCode, 0) << two.err;
    expectSameFrames(out, 1, kFrames);
}

TEST(SimResume, AChangedSceneIsRefusedUnlessForced) {
    const fs::path dir = scratchDir("changed");
    const fs::path scene = writeSmallScene(dir, "small", kFrames);
    const fs::path out = dir / "out";
    ASSERT_EQ(runSim({scene.string(), "-o", out.string(), "-q", "--frames", "3"}).exitCode, 0);
    const auto before = listFiles(out);
    const std::string frame3 = slurp(out / "small_0003.vdb");
    const CommandResult r = runSim({scene.string(), "-o", out.string(), "-q", "--resume", "--set",
                          "fluid.viscosity=0.02"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("the scene changed"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("/fluid/viscosity: 0.01"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("-> 0.02"), std::string::npos) << r.err;
    EXPECT_EQ(listFiles(out), before);
    EXPECT_EQ(slurp(out / "small_0003.vdb"), frame3);
    // A description change or more frames is not a change of the simulation.
    const CommandResult more = runSim({scene.string(), "-o", out.string(), "-q", "--resume", "--frames",
                             "4", "--set", "description=\"another text\""});
    EXPECT_EQ(more.exitCode, 0) << more.err;
    // Forced: continues from frame 5 with the new viscosity.
    const CommandResult forced = runSim({scene.string(), "-o", out.string(), "-q", "--resume", "--force",
                               "--frames", "5", "--set", "fluid.viscosity=0.02"});
    EXPECT_EQ(forced.exitCode, 0) << forced.err;
    EXPECT_TRUE(fs::exists(out / "small_0005.vdb"));
}

TEST(SimResume, CtrlCStopsAfterTheFrameWithItsStateAndResumes) {
    const fs::path dir = scratchDir("sigint");
    const fs::path scene = writeSmallScene(dir, "small", kFrames);
    const fs::path out = dir / "out";
    const pid_t pid = startSim({scene.string(), "-o", out.string(), "-q", "--no-surface"});
    for (int i = 0; i < 400 && !fs::exists(out / frameName(2)); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    ::kill(pid, SIGINT);
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status)) << "killed by the signal instead of stopping";
    EXPECT_EQ(WEXITSTATUS(status), 130);
    // It stopped after a whole frame, and that frame has its restart state.
    int last = 0;
    while (fs::exists(out / frameName(last + 1))) ++last;
    ASSERT_GE(last, 2);
    ASSERT_LT(last, kFrames);
    char state[32];
    std::snprintf(state, sizeof state, "small_%04d.state", last);
    EXPECT_TRUE(fs::exists(out / state));
    for (const std::string& name : listFiles(out)) EXPECT_EQ(name.find(".tmp."), std::string::npos) << name;
    const CommandResult r = runSim({scene.string(), "-o", out.string(), "-q", "--no-surface", "--resume"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    expectSameFrames(out, 1, kFrames);
}

// DFSPH through the tool (pressure.solver set on the command line), with everything that
// changes during a run (an oscillating obstacle, a source, a sink, an open face): the run
// reports its solver's iterations in the summary and in stats.jsonl, and a run stopped after
// frame 4 and resumed gives the frames of an uninterrupted one.
TEST(SimResume, DfsphWithMovingObstacleAndFlowResumesBitIdentically) {
    const fs::path dir = scratchDir("dfsph");
    const fs::path scene = writeFlowScene(dir, "flow", 8);
    const std::vector<std::string> dfsph = {"--set", "pressure.solver=dfsph", "--set",
                                            "kernel.type=cubicSpline", "--no-surface", "-q"};
    auto args = [&](const fs::path& out, std::vector<std::string> more) {
        std::vector<std::string> a = {scene.string(), "-o", out.string()};
        a.insert(a.end(), dfsph.begin(), dfsph.end());
        a.insert(a.end(), more.begin(), more.end());
        return a;
    };
    const CommandResult straight = runSim(args(dir / "straight", {"--threads", "2"}));
    ASSERT_EQ(straight.exitCode, 0) << straight.err;
    EXPECT_NE(straight.out.find("pressure and"), std::string::npos) << straight.out;
    const std::string stats = slurp(dir / "straight" / "flow.stats.jsonl");
    EXPECT_NE(stats.find("\"pressureIterations\":"), std::string::npos);
    EXPECT_NE(stats.find("\"unconvergedSolves\":0"), std::string::npos);
    ASSERT_EQ(runSim(args(dir / "resumed", {"--frames", "4", "--threads", "1"})).exitCode, 0);
    const CommandResult resumed = runSim(args(dir / "resumed", {"--resume", "--threads", "1"}));
    ASSERT_EQ(resumed.exitCode, 0) << resumed.err;
    for (int f = 1; f <= 8; ++f) {
        char name[32];
        std::snprintf(name, sizeof name, "flow_%04d.vdb", f);
        EXPECT_EQ(compareVdbFiles(dir / "straight" / name, dir / "resumed" / name), "")
            << "frame " << f;
    }
}

// time.settle relaxes the fluid before frame 1 of a fresh run; a resumed run continues from
// its restart state and does not settle again, so its frames are those of the straight run.
TEST(SimResume, ASettledRunResumesWithoutSettlingAgain) {
    const fs::path dir = scratchDir("settle");
    const fs::path scene = writeSmallScene(dir, "small", 6);
    auto args = [&](const fs::path& out, std::vector<std::string> more) {
        std::vector<std::string> a = {scene.string(), "-o",    out.string(),
                                      "--no-surface", "--set", "time.settle=0.1"};
        a.insert(a.end(), more.begin(), more.end());
        return a;
    };
    const CommandResult straight = runSim(args(dir / "straight", {}));
    ASSERT_EQ(straight.exitCode, 0) << straight.err;
    EXPECT_NE(straight.err.find("settling 0.1 s before frame 1"), std::string::npos)
        << straight.err;
    EXPECT_NE(straight.err.find("settled in"), std::string::npos) << straight.err;
    // The settled run starts elsewhere than the sampled one.
    EXPECT_NE(compareVdbFiles(referenceRun() / frameName(1), dir / "straight" / frameName(1)), "");
    const CommandResult first = runSim(args(dir / "resumed", {"--frames", "3"}));
    ASSERT_EQ(first.exitCode, 0) << first.err;
    const CommandResult resumed = runSim(args(dir / "resumed", {"--resume"}));
    ASSERT_EQ(resumed.exitCode, 0) << resumed.err;
    EXPECT_EQ(resumed.err.find("settling"), std::string::npos) << resumed.err;
    for (int f = 1; f <= 6; ++f)
        EXPECT_EQ(compareVdbFiles(dir / "straight" / frameName(f), dir / "resumed" / frameName(f)),
                  "")
            << "frame " << f;
}
