// sph_whitewater as a user runs it on sph_sim's frames: the same files for 1 and 2 threads,
// counts in whitewater.jsonl that add up, and a damaged or missing points file, a bad option
// named with exit status 2 and the frames before it kept.

#include "SimTestSupport.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

using namespace sph::test;

namespace {

CommandResult runWhitewater(const std::vector<std::string>& args) {
    std::vector<std::string> argv = {SPH_WHITEWATER_EXE};
    argv.insert(argv.end(), args.begin(), args.end());
    return runProgram(argv);
}

std::vector<std::string> lines(const fs::path& path) {
    std::ifstream in(path);
    std::vector<std::string> out;
    for (std::string line; std::getline(in, line);)
        out.push_back(line);
    return out;
}

/// The integer after "key": in a JSON line.
long field(const std::string& line, const std::string& key) {
    const std::size_t at = line.find("\"" + key + "\": ");
    return at == std::string::npos ? -1 : std::stol(line.substr(at + key.size() + 4));
}

/// A small dam break of 8 frames and its frames folder (written once).
fs::path frames() {
    static const fs::path dir = [] {
        const fs::path d = scratchDir("whitewater_cli");
        const fs::path scene = writeSmallScene(d, "ww", 8);
        const CommandResult run = runSim({scene.string(), "-o", (d / "frames").string(), "-q"});
        EXPECT_EQ(0, run.exitCode) << run.err;
        return d;
    }();
    return dir / "frames";
}

/// Generous rates: the small scene is slow and coarse.
const std::vector<std::string> kRates = {"--trapped-air-rate", "5000", "--wave-crest-rate",
                                         "5000", "--kinetic-energy", "0.01,0.5"};

} // namespace

TEST(WhitewaterCli, SameFilesForOneAndTwoThreadsAndCountsThatAddUp) {
    const fs::path in = frames(), out1 = in.parent_path() / "w1", out2 = in.parent_path() / "w2";
    std::vector<std::string> args = {in.string(), "-o", out1.string(), "--threads", "1"};
    args.insert(args.end(), kRates.begin(), kRates.end());
    const CommandResult one = runWhitewater(args);
    ASSERT_EQ(0, one.exitCode) << one.err;
    args[2] = out2.string();
    args[4] = "2";
    const CommandResult two = runWhitewater(args);
    ASSERT_EQ(0, two.exitCode) << two.err;
    const std::vector<std::string> stats = lines(out1 / "whitewater.jsonl");
    ASSERT_EQ(8u, stats.size());
    long total = 0, most = 0;
    for (int f = 1; f <= 8; ++f) {
        char name[32];
        std::snprintf(name, sizeof name, "ww_%04d.ply", f);
        ASSERT_TRUE(fs::exists(out1 / name)) << name;
        EXPECT_EQ(slurp(out1 / name), slurp(out2 / name)) << name;
        const std::string& line = stats[std::size_t(f - 1)];
        const long now = field(line, "total");
        EXPECT_EQ(total + field(line, "generated") - field(line, "removed"), now) << line;
        EXPECT_EQ(now, field(line, "spray") + field(line, "foam") + field(line, "bubbles"))
            << line;
        // The file holds them all.
        EXPECT_NE(std::string::npos,
                  slurp(out1 / name).find("element vertex " + std::to_string(now) + "\n"));
        total = now;
        most = std::max(most, now);
    }
    EXPECT_GT(most, 0) << "no whitewater at all";
    EXPECT_EQ(slurp(out1 / "whitewater.jsonl"),
              slurp(out2 / "whitewater.jsonl"));
}

TEST(WhitewaterCli, DamagedOrMissingPointsAndBadOptionsAreNamed) {
    const fs::path good = frames();
    const fs::path dir = good.parent_path() / "damaged", in = dir / "frames", out = dir / "out";
    fs::remove_all(dir);
    fs::create_directories(dir);
    fs::copy(good, in, fs::copy_options::recursive);
    // Frame 3's points cut short: frames 1 and 2 are written, then it stops, naming it.
    const std::string points = (in / "points" / "ww_0003.vdb").string();
    const std::string bytes = slurp(points);
    std::ofstream(points, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() / 3);
    CommandResult r = runWhitewater({in.string(), "-o", out.string()});
    EXPECT_EQ(2, r.exitCode);
    EXPECT_NE(std::string::npos, r.err.find(points + ": ")) << r.err;
    EXPECT_TRUE(fs::exists(out / "ww_0002.ply"));
    EXPECT_FALSE(fs::exists(out / "ww_0003.ply"));
    EXPECT_EQ(2u, lines(out / "whitewater.jsonl").size());
    for (const auto& e : fs::directory_iterator(out))
        EXPECT_EQ(std::string::npos, e.path().filename().string().find(".tmp")) << e.path();
    // Gone (a run made with --no-points).
    fs::remove(points);
    r = runWhitewater({in.string(), "-o", out.string()});
    EXPECT_EQ(2, r.exitCode);
    EXPECT_NE(std::string::npos, r.err.find(points + " does not exist")) << r.err;
    // Options.
    r = runWhitewater({good.string(), "-o", out.string(), "--container", "1,2,3"});
    EXPECT_EQ(2, r.exitCode);
    EXPECT_NE(std::string::npos, r.err.find("--container: '1,2,3' needs 6 numbers")) << r.err;
    r = runWhitewater({good.string(), "-o", out.string(), "--wave-crest", "4,1"});
    EXPECT_EQ(2, r.exitCode);
    EXPECT_NE(std::string::npos, r.err.find("waveCrest")) << r.err;
    r = runWhitewater({(dir / "nothing").string(), "-o", out.string()});
    EXPECT_EQ(2, r.exitCode);
    EXPECT_NE(std::string::npos, r.err.find((dir / "nothing").string())) << r.err;
}
