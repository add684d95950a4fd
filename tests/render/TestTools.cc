/// End-to-end runs of sph_render and sph_view as a user would start them. sph_view gets its
/// own Xvfb server on a free display (-displayfd), so the tests need no display of their own.

#include "TestMeshes.h"

#include <render/Image.h>

#include <gtest/gtest.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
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

struct Outcome {
    int status = -1;
    std::string output; // stdout and stderr together
};

Outcome run(const std::string& command) {
    Outcome result;
    // A hung tool fails the test instead of stalling the suite.
    FILE* pipe = ::popen(("timeout 60 " + command + " 2>&1").c_str(), "r");
    if (!pipe)
        return result;
    char buffer[512];
    while (std::fgets(buffer, sizeof(buffer), pipe))
        result.output += buffer;
    const int status = ::pclose(pipe);
    result.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return result;
}

std::string quoted(const std::string& s) {
    return "'" + s + "'";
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
    const Outcome missing =
        run(quoted(SPH_RENDER_EXE) + " " + root + "/nothing -o " + root + "/out");
    EXPECT_NE(0, missing.status);
    EXPECT_EQ("sph_render: " + root + "/nothing: no such folder\n", missing.output);
    const Outcome empty = run(quoted(SPH_RENDER_EXE) + " " + root + " -o " + root + "/out");
    EXPECT_NE(0, empty.status);
    EXPECT_EQ("sph_render: " + root + ": no meshes (.ply, .obj, .stl, .off) in the folder\n",
              empty.output);
    EXPECT_FALSE(fs::exists(root + "/out"));
    fs::remove_all(root);
}

TEST(SphRender, RejectsBadOptions) {
    const std::string input = makeSequence(1);
    const Outcome size =
        run(quoted(SPH_RENDER_EXE) + " " + input + " -o " + input + "/o --size 12");
    EXPECT_NE(0, size.status);
    EXPECT_NE(std::string::npos, size.output.find("--size: '12'")) << size.output;
    const Outcome noOutput = run(quoted(SPH_RENDER_EXE) + " " + input);
    EXPECT_NE(0, noOutput.status);
    EXPECT_NE(std::string::npos, noOutput.output.find("--output")) << noOutput.output;
    const Outcome help = run(quoted(SPH_RENDER_EXE) + " --help");
    EXPECT_EQ(0, help.status);
    EXPECT_NE(std::string::npos, help.output.find("--video")) << help.output;
    const Outcome version = run(quoted(SPH_RENDER_EXE) + " --version");
    EXPECT_EQ(0, version.status);
    EXPECT_EQ(0u, version.output.find("sph_render ")) << version.output;
    fs::remove_all(input);
}

TEST(SphRender, RendersEveryMeshToANamedPng) {
    const std::string input = makeSequence(3);
    const std::string output = input + "/renders";
    const Outcome r = run(quoted(SPH_RENDER_EXE) + " " + input + " -o " + output +
                          " --size 96x64 --camera 0,20 -q");
    ASSERT_EQ(0, r.status) << r.output;
    EXPECT_EQ("", r.output);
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
    const Outcome r = run("env DISPLAY=" + server.display() + " " + quoted(SPH_VIEW_EXE) + " " +
                          input + " --fps 30 --exit-after 10 --size 320x240 --screenshot " + shot);
    ASSERT_EQ(2, r.status) << r.output;
    EXPECT_NE(std::string::npos, r.output.find("skipping " + input + "/drop_0003.ply: "))
        << r.output;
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
        const Outcome r = run("env DISPLAY=" + server.display() + " " + quoted(SPH_VIEW_EXE) + " " +
                              input + " --fps 60 --exit-after " + std::to_string(9 + k) +
                              " --size 200x150 --screenshot " + shot);
        ASSERT_EQ(2, r.status) << r.output;
        rows[k] = waterRow(readPng(shot));
        ASSERT_GT(rows[k], 0.0) << "no water in " << shot;
    }
    EXPECT_GT(rows[1], rows[0] + 5.0); // drop_0001 sits lower in the picture than drop_0004
    fs::remove_all(input);
}

TEST(SphView, OneMeshLoopsOnItselfUntilExitAfter)
{
    const Xvfb server;
    ASSERT_FALSE(server.display().empty()) << "Xvfb did not start (package xvfb)";
    const std::string input = makeSequence(1);
    const std::string shot = input + "/shot.png";
    const Outcome r = run("env DISPLAY=" + server.display() + " " + quoted(SPH_VIEW_EXE) + " " +
                          input + " --fps 60 --exit-after 5 --size 160x120 --screenshot " + shot);
    ASSERT_EQ(0, r.status) << r.output;
    EXPECT_GT(content(readPng(shot)).first, 160u * 120u / 4u);
    fs::remove_all(input);
}

TEST(SphView, PreloadAndTimedExit) {
    const Xvfb server;
    ASSERT_FALSE(server.display().empty()) << "Xvfb did not start (package xvfb)";
    const std::string input = makeSequence(3);
    const std::string shot = input + "/shot.png";
    const Outcome r =
        run("env DISPLAY=" + server.display() + " " + quoted(SPH_VIEW_EXE) + " " + input +
            " --preload --exit-after 0.5s --size 200x150 --screenshot " + shot);
    ASSERT_EQ(0, r.status) << r.output;
    EXPECT_GT(content(readPng(shot)).first, 200u * 150u / 4u);
    fs::remove_all(input);
}

TEST(SphView, RejectsABadFolderAndNoDisplay) {
    const std::string root = test::makeTempFolder("viewbad");
    const Outcome missing = run(quoted(SPH_VIEW_EXE) + " " + root + "/nothing --exit-after 1");
    EXPECT_NE(0, missing.status);
    EXPECT_EQ("sph_view: " + root + "/nothing: no such folder\n", missing.output);
    const std::string input = makeSequence(1);
    const Outcome noDisplay = run("env -u DISPLAY -u WAYLAND_DISPLAY " + quoted(SPH_VIEW_EXE) +
                                  " " + input + " --exit-after 1");
    EXPECT_NE(0, noDisplay.status);
    EXPECT_NE(std::string::npos, noDisplay.output.find("sph_view: cannot open a window"))
        << noDisplay.output;
    const Outcome badExit = run(quoted(SPH_VIEW_EXE) + " " + input + " --exit-after soon");
    EXPECT_NE(0, badExit.status);
    EXPECT_NE(std::string::npos, badExit.output.find("--exit-after: 'soon'")) << badExit.output;
    fs::remove_all(root);
    fs::remove_all(input);
}
