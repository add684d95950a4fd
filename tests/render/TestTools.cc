/// End-to-end runs of sph_render and sph_view as a user would start them. sph_view gets its
/// own Xvfb server on a free display (-displayfd), so the tests need no display of their own.

#include "TestMeshes.h"

#include <Commands.h>

#include <render/Image.h>

#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace fs = std::filesystem;
using namespace sph::render;

namespace {

using sph::test::CommandResult;
using sph::test::quote;

/// Runs @a command (a shell line), stdout and stderr together in `out`; a hung tool fails the
/// test instead of stalling the suite.
CommandResult run(const std::string& command) {
    return sph::test::runShell(command, sph::test::Output::Merged, 60);
}

/// Xvfb on a display it picks itself, stopped at the end of the scope.
class Xvfb {
public:
    Xvfb() {
        int fds[2];
        if (::pipe(fds) != 0)
            return;
        const std::string fd = std::to_string(fds[1]);
        std::vector<std::string> args = {"Xvfb",       "-displayfd", fd,    "-screen", "0",
                                         "800x600x24", "-nolisten",  "tcp", "-noreset"};
        std::vector<char*> argv;
        for (auto& a : args)
            argv.push_back(a.data());
        argv.push_back(nullptr);
        posix_spawn_file_actions_t actions;
        posix_spawn_file_actions_init(&actions);
        posix_spawn_file_actions_addclose(&actions, fds[0]);
        if (posix_spawnp(&mPid, "Xvfb", &actions, nullptr, argv.data(), environ) != 0)
            mPid = -1;
        posix_spawn_file_actions_destroy(&actions);
        ::close(fds[1]);
        std::string number;
        char c;
        while (mPid > 0 && ::read(fds[0], &c, 1) == 1 && c != '\n')
            number += c;
        ::close(fds[0]);
        if (!number.empty())
            mDisplay = ":" + number;
    }
    ~Xvfb() {
        if (mPid > 0) {
            ::kill(mPid, SIGTERM);
            int status;
            ::waitpid(mPid, &status, 0);
        }
    }
    /// ":N", empty if Xvfb did not start.
    const std::string& display() const { return mDisplay; }

private:
    pid_t mPid = -1;
    std::string mDisplay;
};

/// sph_view with @a args (a shell line) on the display of @a server.
CommandResult runView(const Xvfb& server, const std::string& args) {
    return run("env DISPLAY=" + server.display() + " " + quote(SPH_VIEW_EXE) + " " + args);
}

std::string makeSequence(int frames) {
    const std::string folder = test::makeTempFolder("tool");
    for (int k = 0; k < frames; ++k) {
        char name[64];
        std::snprintf(name, sizeof(name), "/drop_%04d.ply", k + 1);
        test::writeMesh(folder + name,
                        test::makeSphere(Eigen::Vector3f(0, 0.5f + 0.1f * k, 0), 0.4f, 32, 16));
    }
    return folder;
}

/// Pixels that differ from the top-left pixel (the background there), and distinct colours.
std::pair<size_t, size_t> content(const Image& image) {
    size_t different = 0;
    std::set<uint32_t> colours;
    const uint8_t* bg = image.at(0, 0);
    for (size_t i = 0; i < image.pixels.size(); i += 4) {
        const uint8_t* p = &image.pixels[i];
        if (p[0] != bg[0] || p[1] != bg[1] || p[2] != bg[2])
            ++different;
        colours.insert(uint32_t(p[0]) << 16 | uint32_t(p[1]) << 8 | p[2]);
    }
    return {different, colours.size()};
}

} // namespace

TEST(SphRender, RejectsABadFolderNamingIt) {
    const std::string root = test::makeTempFolder("renderbad");
    const CommandResult missing =
        run(quote(SPH_RENDER_EXE) + " " + root + "/nothing -o " + root + "/out");
    EXPECT_NE(0, missing.exitCode);
    EXPECT_EQ("sph_render: " + root + "/nothing: no such folder\n", missing.out);
    const CommandResult empty = run(quote(SPH_RENDER_EXE) + " " + root + " -o " + root + "/out");
    EXPECT_NE(0, empty.exitCode);
    EXPECT_EQ("sph_render: " + root + ": no meshes (.ply, .obj, .stl, .off) in the folder\n",
              empty.out);
    EXPECT_FALSE(fs::exists(root + "/out"));
    fs::remove_all(root);
}

TEST(SphRender, RejectsBadOptions) {
    const std::string input = makeSequence(1);
    const CommandResult size =
        run(quote(SPH_RENDER_EXE) + " " + input + " -o " + input + "/o --size 12");
    EXPECT_NE(0, size.exitCode);
    EXPECT_NE(std::string::npos, size.out.find("--size: '12'")) << size.out;
    const CommandResult noOutput = run(quote(SPH_RENDER_EXE) + " " + input);
    EXPECT_NE(0, noOutput.exitCode);
    EXPECT_NE(std::string::npos, noOutput.out.find("--output")) << noOutput.out;
    const CommandResult help = run(quote(SPH_RENDER_EXE) + " --help");
    EXPECT_EQ(0, help.exitCode);
    EXPECT_NE(std::string::npos, help.out.find("--video")) << help.out;
    const CommandResult version = run(quote(SPH_RENDER_EXE) + " --version");
    EXPECT_EQ(0, version.exitCode);
    EXPECT_EQ(0u, version.out.find("sph_render ")) << version.out;
    fs::remove_all(input);
}

TEST(SphRender, RendersEveryMeshToANamedPng) {
    const std::string input = makeSequence(3);
    const std::string output = input + "/renders";
    const CommandResult r = run(quote(SPH_RENDER_EXE) + " " + input + " -o " + output +
                                " --size 96x64 --camera 0,20 -q");
    ASSERT_EQ(0, r.exitCode) << r.out;
    EXPECT_EQ("", r.out);
    for (const char* name : {"drop_0001.png", "drop_0002.png", "drop_0003.png"}) {
        const Image image = readPng(output + "/" + name);
        EXPECT_EQ(96, image.width);
        EXPECT_EQ(64, image.height);
        EXPECT_GT(content(image).first, 96u * 64u / 4u) << name;
    }
    fs::remove_all(input);
}

TEST(SphView, PlaysUnderXvfbQuitsOnItsOwnAndTakesAScreenshot) {
    const Xvfb server;
    ASSERT_FALSE(server.display().empty()) << "Xvfb did not start (package xvfb)";
    const std::string input = makeSequence(4);
    std::ofstream(input + "/drop_0003.ply") << "broken\n"; // reported, skipped, exit status 2
    const std::string shot = input + "/shot.png";
    const CommandResult r =
        runView(server, input + " --fps 30 --exit-after 10 --size 320x240 --screenshot " + shot);
    ASSERT_EQ(2, r.exitCode) << r.out;
    EXPECT_NE(std::string::npos, r.out.find("skipping " + input + "/drop_0003.ply: ")) << r.out;
    const Image image = readPng(shot);
    EXPECT_EQ(320, image.width);
    EXPECT_EQ(240, image.height);
    const auto [different, colours] = content(image);
    EXPECT_GT(different, 320u * 240u / 4u); // sphere and floor over the background
    EXPECT_GT(colours, 50u);                // shaded, not flat
    fs::remove_all(input);
}

/// Mean image row of the water-coloured (blue) pixels.
double waterRow(const Image& image) {
    double sum = 0.0;
    size_t n = 0;
    for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < image.width; ++x) {
            const uint8_t* p = image.at(x, y);
            if (p[2] > p[0] + 60) {
                sum += y;
                ++n;
            }
        }
    }
    return n ? sum / double(n) : -1.0;
}

TEST(SphView, PlaysInOrderSkipsBrokenMeshesAndLoops) {
    const Xvfb server;
    ASSERT_FALSE(server.display().empty()) << "Xvfb did not start (package xvfb)";
    const std::string input = makeSequence(4); // drop_0001 lowest ... drop_0004 highest
    std::ofstream(input + "/drop_0003.ply") << "broken\n";
    // Shown: 1 2 4 | 1 2 4 | 1 2 4 | 1: the 9th frame is drop_0004, the 10th drop_0001.
    double rows[2];
    for (int k = 0; k < 2; ++k) {
        const std::string shot = input + "/shot" + std::to_string(k) + ".png";
        const CommandResult r =
            runView(server, input + " --fps 60 --exit-after " + std::to_string(9 + k) +
                                " --size 200x150 --screenshot " + shot);
        ASSERT_EQ(2, r.exitCode) << r.out;
        rows[k] = waterRow(readPng(shot));
        ASSERT_GT(rows[k], 0.0) << "no water in " << shot;
    }
    EXPECT_GT(rows[1], rows[0] + 5.0); // drop_0001 sits lower in the picture than drop_0004
    fs::remove_all(input);
}

namespace {

/// sph_view on a fresh Xvfb playing makeSequence(@a frames) with @a options and a @a width x
/// @a height screenshot: it exits 0 and the scene covers more than a quarter of the picture.
void expectPlaysAndShows(int frames, const std::string& options, unsigned width, unsigned height) {
    const Xvfb server;
    ASSERT_FALSE(server.display().empty()) << "Xvfb did not start (package xvfb)";
    const std::string input = makeSequence(frames);
    const std::string shot = input + "/shot.png";
    const std::string size = std::to_string(width) + "x" + std::to_string(height);
    const CommandResult r =
        runView(server, input + " " + options + " --size " + size + " --screenshot " + shot);
    ASSERT_EQ(0, r.exitCode) << r.out;
    EXPECT_GT(content(readPng(shot)).first, width * height / 4u);
    fs::remove_all(input);
}

} // namespace

TEST(SphView, OneMeshLoopsOnItselfUntilExitAfter) {
    expectPlaysAndShows(1, "--fps 60 --exit-after 5", 160, 120);
}

TEST(SphView, PreloadAndTimedExit) {
    expectPlaysAndShows(3, "--preload --exit-after 0.5s", 200, 150);
}

TEST(SphView, RejectsABadFolderAndNoDisplay) {
    const std::string root = test::makeTempFolder("viewbad");
    const CommandResult missing = run(quote(SPH_VIEW_EXE) + " " + root + "/nothing --exit-after 1");
    EXPECT_NE(0, missing.exitCode);
    EXPECT_EQ("sph_view: " + root + "/nothing: no such folder\n", missing.out);
    const std::string input = makeSequence(1);
    const CommandResult noDisplay = run("env -u DISPLAY -u WAYLAND_DISPLAY " + quote(SPH_VIEW_EXE) +
                                        " " + input + " --exit-after 1");
    EXPECT_NE(0, noDisplay.exitCode);
    EXPECT_NE(std::string::npos, noDisplay.out.find("sph_view: cannot open a window"))
        << noDisplay.out;
    const CommandResult badExit = run(quote(SPH_VIEW_EXE) + " " + input + " --exit-after soon");
    EXPECT_NE(0, badExit.exitCode);
    EXPECT_NE(std::string::npos, badExit.out.find("--exit-after: 'soon'")) << badExit.out;
    fs::remove_all(root);
    fs::remove_all(input);
}

namespace {

/// Pixels of the colour (0.6, 0.3, 0.15) lit by white light: R = 2 G = 4 B to 8-bit rounding.
size_t obstacleHuePixels(const Image& image) {
    size_t n = 0;
    for (size_t i = 0; i < image.pixels.size(); i += 4) {
        const uint8_t* p = &image.pixels[i];
        n += p[0] >= 10 && std::abs(2.0 * p[1] - p[0]) <= 2.0 && std::abs(4.0 * p[2] - p[0]) <= 4.0;
    }
    return n;
}

/// sph_sim's obstacle meshes for makeSequence(@a frames): a box beside the drop, one a frame.
std::string makeObstacles(int frames) {
    const std::string folder = test::makeTempFolder("toolobstacles");
    for (int k = 0; k < frames; ++k) {
        char name[64];
        std::snprintf(name, sizeof(name), "/drop_obstacles_%04d.ply", k + 1);
        const Eigen::Vector3f c(0.8f, 0.2f + 0.1f * k, 0.0f), h(0.2f, 0.2f, 0.2f);
        test::writeMesh(folder + name, test::makeBox(c - h, c + h));
    }
    return folder;
}

const std::string kObstacleColourArg = " --obstacle-color 0.6,0.3,0.15";

} // namespace

TEST(SphRender, DrawsTheObstaclesInTheirColourAndRejectsMissingOnes) {
    const std::string input = makeSequence(3);
    const std::string obstacles = makeObstacles(3);
    const std::string output = input + "/renders";
    const CommandResult r =
        run(quote(SPH_RENDER_EXE) + " " + input + " -o " + output +
            " --size 96x64 --samples 0 --obstacles " + obstacles + kObstacleColourArg);
    ASSERT_EQ(0, r.exitCode) << r.out;
    EXPECT_NE(std::string::npos, r.out.find("sph_render: obstacles drawn from " + obstacles +
                                            "/drop_obstacles_0001.ply ... (3 meshes)\n"))
        << r.out;
    for (const char* name : {"drop_0001.png", "drop_0002.png", "drop_0003.png"})
        EXPECT_GT(obstacleHuePixels(readPng(output + "/" + name)), 96u * 64u / 40u) << name;
    // Without --obstacles, no pixel has their hue.
    const CommandResult plain =
        run(quote(SPH_RENDER_EXE) + " " + input + " -o " + output + " --size 96x64 --samples 0 -q");
    ASSERT_EQ(0, plain.exitCode) << plain.out;
    EXPECT_EQ(0u, obstacleHuePixels(readPng(output + "/drop_0001.png")));

    // A missing --obstacles path, or a frame without its obstacle mesh: exit 1, nothing written.
    const std::string fresh = input + "/fresh";
    const CommandResult missing = run(quote(SPH_RENDER_EXE) + " " + input + " -o " + fresh +
                                      " --obstacles " + obstacles + "/none");
    EXPECT_EQ(1, missing.exitCode);
    EXPECT_EQ("sph_render: " + obstacles + "/none: no such obstacle mesh or folder\n", missing.out);
    fs::remove(obstacles + "/drop_obstacles_0002.ply");
    const CommandResult gap = run(quote(SPH_RENDER_EXE) + " " + input + " -o " + fresh +
                                  " --video " + input + "/drop.mp4 --obstacles " + obstacles);
    EXPECT_EQ(1, gap.exitCode);
    EXPECT_EQ("sph_render: " + obstacles +
                  "/drop_obstacles_0002.ply: no such obstacle mesh (for "
                  "frame 2, " +
                  input + "/drop_0002.ply)\n",
              gap.out);
    const CommandResult badColour =
        run(quote(SPH_RENDER_EXE) + " " + input + " -o " + fresh + " --obstacle-color 1,2");
    EXPECT_EQ(1, badColour.exitCode);
    EXPECT_NE(std::string::npos, badColour.out.find("--obstacle-color: '1,2' needs 3 numbers"))
        << badColour.out;
    EXPECT_FALSE(fs::exists(fresh));
    EXPECT_FALSE(fs::exists(input + "/drop.mp4"));
    fs::remove_all(input);
    fs::remove_all(obstacles);
}

TEST(SphView, DrawsTheObstaclesAndRejectsMissingOnes) {
    const std::string input = makeSequence(3);
    const std::string obstacles = makeObstacles(3);
    // Checked before a window opens: no display needed.
    const CommandResult missing = run("env -u DISPLAY " + quote(SPH_VIEW_EXE) + " " + input +
                                      " --obstacles " + obstacles + "/none --exit-after 1");
    EXPECT_EQ(1, missing.exitCode);
    EXPECT_EQ("sph_view: " + obstacles + "/none: no such obstacle mesh or folder\n", missing.out);
    std::ofstream(obstacles + "/drop_obstacles_0003.ply") << "broken\n";
    const CommandResult broken =
        run("env -u DISPLAY " + quote(SPH_VIEW_EXE) + " " + input + " --obstacles " + obstacles +
            "/drop_obstacles_0003.ply --exit-after 1");
    EXPECT_EQ(1, broken.exitCode);
    EXPECT_EQ(0u, broken.out.find("sph_view: " + obstacles + "/drop_obstacles_0003.ply: "))
        << broken.out;

    const Xvfb server;
    ASSERT_FALSE(server.display().empty()) << "Xvfb did not start (package xvfb)";
    // A sequence whose third obstacle mesh is broken: frames 1 and 2 play, then it stops.
    const std::string shot = input + "/shot.png";
    const CommandResult stops =
        runView(server, input + " --fps 60 --exit-after 10 --size 160x120 --obstacles " +
                            obstacles + " --screenshot " + shot);
    EXPECT_EQ(1, stops.exitCode) << stops.out;
    EXPECT_NE(std::string::npos,
              stops.out.find("sph_view: " + obstacles + "/drop_obstacles_0003.ply: "))
        << stops.out;
    fs::remove(obstacles + "/drop_obstacles_0003.ply");
    const CommandResult gap =
        runView(server, input + " --preload --obstacles " + obstacles + " --exit-after 1");
    EXPECT_EQ(1, gap.exitCode);
    EXPECT_EQ("sph_view: " + obstacles +
                  "/drop_obstacles_0003.ply: no such obstacle mesh (for "
                  "frame 3, " +
                  input + "/drop_0003.ply)\n",
              gap.out);

    // With all of them: played, and the obstacles in their colour in the picture.
    const std::string good = makeObstacles(3);
    const CommandResult r =
        runView(server, input +
                            " --fps 60 --exit-after 4 --size 160x120 --samples 0 "
                            "--obstacles " +
                            good + kObstacleColourArg + " --screenshot " + shot);
    ASSERT_EQ(0, r.exitCode) << r.out;
    EXPECT_GT(obstacleHuePixels(readPng(shot)), 160u * 120u / 40u);
    const CommandResult still = runView(server, input +
                                                    " --preload --exit-after 2 --size 160x120 "
                                                    "--samples 0 --obstacles " +
                                                    good + "/drop_obstacles_0002.ply" +
                                                    kObstacleColourArg + " --screenshot " + shot);
    ASSERT_EQ(0, still.exitCode) << still.out;
    EXPECT_GT(obstacleHuePixels(readPng(shot)), 160u * 120u / 40u);
    fs::remove_all(input);
    fs::remove_all(obstacles);
    fs::remove_all(good);
}

namespace {

/// Pixels of the default container outline's neutral grey (lit 0.85 grey: r = g = b, not
/// clipped white), which neither the blue drop, the floor nor the background has.
size_t outlinePixels(const Image& image) {
    size_t n = 0;
    for (size_t i = 0; i < image.pixels.size(); i += 4) {
        const uint8_t* p = &image.pixels[i];
        if (p[0] == p[1] && p[1] == p[2] && p[0] >= 60 && p[0] <= 250)
            ++n;
    }
    return n;
}

} // namespace

TEST(SphRenderAndView, DrawTheContainerFromTheSceneOrNumbersAndNameABadOne) {
    const std::string input = makeSequence(2);
    const std::string scene = input + "/scene.json";
    std::ofstream(scene) << R"({"container": {"min": [-1, 0, -1], "max": [1, 2, 1]}})";
    const std::string output = input + "/renders";
    const std::string common = " --size 160x120 --samples 0 -q";
    const CommandResult plain = run(quote(SPH_RENDER_EXE) + " " + input + " -o " + output + common);
    ASSERT_EQ(0, plain.exitCode) << plain.out;
    EXPECT_LT(outlinePixels(readPng(output + "/drop_0001.png")), 5u);
    for (const std::string& box : {scene, std::string("-1,0,-1,1,2,1")}) {
        const CommandResult r = run(quote(SPH_RENDER_EXE) + " " + input + " -o " + output +
                                    common + " --container " + box);
        ASSERT_EQ(0, r.exitCode) << r.out;
        EXPECT_GT(outlinePixels(readPng(output + "/drop_0001.png")), 150u) << box;
    }
    const std::string fresh = input + "/fresh";
    std::ofstream(input + "/bad.json") << R"({"container": {"min": [0, 0, 0]}})";
    const CommandResult bad = run(quote(SPH_RENDER_EXE) + " " + input + " -o " + fresh +
                                  " --container " + input + "/bad.json");
    EXPECT_EQ(1, bad.exitCode);
    EXPECT_EQ("sph_render: --container: " + input + "/bad.json: /container/max: missing\n", bad.out);
    EXPECT_FALSE(fs::exists(fresh));

    const Xvfb server;
    ASSERT_FALSE(server.display().empty()) << "Xvfb did not start (package xvfb)";
    const std::string shot = input + "/shot.png";
    const CommandResult view = runView(server, input + " --preload --exit-after 2 --size 160x120 "
                                                       "--samples 0 --container " + scene +
                                                       " --screenshot " + shot);
    ASSERT_EQ(0, view.exitCode) << view.out;
    EXPECT_GT(outlinePixels(readPng(shot)), 150u);
    const CommandResult viewBad = run("env -u DISPLAY " + quote(SPH_VIEW_EXE) + " " + input +
                                      " --container 1,2,3 --exit-after 1");
    EXPECT_EQ(1, viewBad.exitCode);
    EXPECT_EQ("sph_view: --container: '1,2,3' needs 6 numbers separated by commas\n",
              viewBad.out);
    fs::remove_all(input);
}

namespace {

/// sph_whitewater's point cloud format (x y z vx vy vz float, kind uchar, id uint) at @a path.
void writeCloud(const std::string& path, const std::vector<Eigen::Vector3f>& points,
                uint8_t kind) {
    std::ofstream out(path, std::ios::binary);
    out << "ply\nformat binary_little_endian 1.0\nelement vertex " << points.size()
        << "\nproperty float x\nproperty float y\nproperty float z\nproperty float vx\n"
           "property float vy\nproperty float vz\nproperty uchar kind\nproperty uint id\n"
           "end_header\n";
    uint32_t id = 0;
    for (const Eigen::Vector3f& p : points) {
        const float row[6] = {p.x(), p.y(), p.z(), 0, 0, 0};
        out.write(reinterpret_cast<const char*>(row), sizeof row);
        out.put(char(kind));
        out.write(reinterpret_cast<const char*>(&id), 4);
        ++id;
    }
}

/// Near-white pixels (the spray's colour), which the blue drop, grey floor and dark background
/// do not have.
size_t whitePixels(const Image& image) {
    size_t n = 0;
    for (size_t i = 0; i < image.pixels.size(); i += 4) {
        const uint8_t* p = &image.pixels[i];
        if (p[0] > 200 && p[1] > 200 && p[2] > 200 && std::abs(int(p[0]) - int(p[2])) < 30)
            ++n;
    }
    return n;
}

} // namespace

TEST(SphRenderAndView, DrawWhitewaterAndNameAMissingCloud) {
    const std::string input = makeSequence(2);
    const std::string white = input + "/white";
    fs::create_directories(white);
    // A ring of spray in front of the drop (its centre at y 0.5, radius 0.4).
    std::vector<Eigen::Vector3f> ring;
    for (int k = 0; k < 40; ++k)
        ring.emplace_back(0.6f * std::cos(0.157f * k), 0.5f + 0.3f * std::sin(0.157f * k), 0.5f);
    writeCloud(white + "/drop_0001.ply", ring, 0);
    writeCloud(white + "/drop_0002.ply", {}, 0);
    const std::string output = input + "/renders";
    const std::string common = " --size 160x120 --samples 0 --look phong";
    const CommandResult r = run(quote(SPH_RENDER_EXE) + " " + input + " -o " + output + common +
                                " --whitewater " + white + " --whitewater-size 0.03");
    ASSERT_EQ(0, r.exitCode) << r.out;
    EXPECT_NE(std::string::npos, r.out.find("40 whitewater particles drawn")) << r.out;
    EXPECT_GT(whitePixels(readPng(output + "/drop_0001.png")), 40u);
    EXPECT_EQ(0u, whitePixels(readPng(output + "/drop_0002.png")));

    const Xvfb server;
    ASSERT_FALSE(server.display().empty()) << "Xvfb did not start (package xvfb)";
    const std::string shot = input + "/shot.png";
    const CommandResult view = runView(server, input + "/drop_0001.ply --preload --exit-after 1 "
                                                       "--size 160x120 --samples 0 --whitewater " +
                                                       white + " --whitewater-size 0.03 "
                                                       "--screenshot " + shot);
    ASSERT_EQ(0, view.exitCode) << view.out;
    EXPECT_GT(whitePixels(readPng(shot)), 40u);

    // Frame 2's cloud missing: named before anything is written.
    fs::remove(white + "/drop_0002.ply");
    const std::string fresh = input + "/fresh";
    const CommandResult bad = run(quote(SPH_RENDER_EXE) + " " + input + " -o " + fresh + common +
                                  " --whitewater " + white);
    EXPECT_EQ(1, bad.exitCode);
    EXPECT_NE(std::string::npos, bad.out.find(white + "/drop_0002.ply: no whitewater point cloud"))
        << bad.out;
    EXPECT_FALSE(fs::exists(fresh));
    fs::remove_all(input);
}
