/// sph_render writing into a disk too small for all its pictures (or its video) and into a
/// read-only folder, as a user runs it: a non-zero exit, an error naming the file and the
/// reason, every picture written before whole (the same pixels as on a normal disk), no
/// temporary left. The small disk is a tmpfs in a private mount namespace or the faultfs shim,
/// each test once with each (tests/support/in_small_tmpfs.sh); sph_render draws headless
/// through EGL.

#include "TestMeshes.h"

#include <Commands.h>
#include <Files.h>
#include <SmallTmpfs.h>

#include <render/Image.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#ifndef SPH_RENDER_EXE
#error "SPH_RENDER_EXE must name the sph_render executable"
#endif

namespace fs = std::filesystem;
using namespace sph::render;

namespace {

constexpr int kFrames = 8;

using sph::test::fileContents;
using sph::test::inSmallTmpfs;
using sph::test::quote;
using sph::test::SmallDisk;
using sph::test::tmpfsPages;

/// Exit status of @a command (a shell line); its stdout and stderr together in @a output. A
/// hung tool fails the test instead of stalling the suite.
int run(const std::string& command, std::string* output) {
    const sph::test::CommandResult r = sph::test::runShell(command, sph::test::Output::Merged, 60);
    *output = r.out;
    return r.exitCode;
}

std::string renderCommand(const fs::path& input, const fs::path& output,
                          const std::string& extra = "") {
    return quote(SPH_RENDER_EXE) + " " + quote(input.string()) + " -o " + quote(output.string()) +
           " --size 320x240 --camera 20,25 -q" + extra;
}

/// A drop rising through kFrames frames, over the checker floor (PNGs of ~20 KB).
fs::path makeSequence(const fs::path& root) {
    const fs::path folder = root / "meshes";
    fs::create_directories(folder);
    for (int k = 1; k <= kFrames; ++k) {
        char name[32];
        std::snprintf(name, sizeof(name), "drop_%04d.ply", k);
        test::writeMesh((folder / name).string(),
                        test::makeSphere(Eigen::Vector3f(0, 0.5f + 0.1f * k, 0), 0.4f, 32, 16));
    }
    return folder;
}

std::string pngName(int k) {
    char name[32];
    std::snprintf(name, sizeof(name), "drop_%04d.png", k);
    return name;
}

/// sph_render's own lines of @a output (Mesa may add warnings of its own, e.g. about a
/// shader cache folder it cannot create).
std::string ownLines(const std::string& output) {
    std::istringstream in(output);
    std::string line, own;
    while (std::getline(in, line)) {
        if (line.rfind("sph_render: ", 0) == 0)
            own += line + "\n";
    }
    return own;
}

/// The same picture: equal size and pixels.
::testing::AssertionResult samePicture(const fs::path& a, const fs::path& b) {
    try {
        const Image x = readPng(a.string()), y = readPng(b.string());
        if (x.width != y.width || x.height != y.height)
            return ::testing::AssertionFailure() << "sizes differ";
        if (x.pixels != y.pixels)
            return ::testing::AssertionFailure() << "pixels differ";
        return ::testing::AssertionSuccess();
    } catch (const std::exception& e) {
        return ::testing::AssertionFailure() << e.what();
    }
}

struct Fixture {
    fs::path root, input, reference;
    std::map<std::string, std::string> pictures; ///< the reference run's PNGs
};

/// Meshes and a run of sph_render on a normal disk (PNGs in ref/out, with @a video also
/// ref/v.mp4).
Fixture prepare(const std::string& name, bool video = false) {
    Fixture f;
    f.root = test::makeTempFolder(name);
    f.input = makeSequence(f.root);
    f.reference = f.root / "ref";
    const std::string extra = video ? " --video " + quote((f.reference / "v.mp4").string()) : "";
    std::string output;
    fs::create_directories(f.reference);
    EXPECT_EQ(0, run(renderCommand(f.input, f.reference / "out", extra), &output)) << output;
    f.pictures = fileContents(f.reference / "out");
    EXPECT_EQ(size_t(kFrames), f.pictures.size());
    return f;
}

/// Each test once with each way to make the small disk.
class SphRenderOutputs : public ::testing::TestWithParam<SmallDisk> {
  protected:
    void SetUp() override {
        if (const std::string why = sph::test::smallDiskUnavailable(GetParam()); !why.empty())
            GTEST_SKIP() << why;
    }
    std::string tag() const { return "_" + sph::test::smallDiskName(GetParam()); }
};

} // namespace

TEST_P(SphRenderOutputs, AFullDiskNamesThePictureAndKeepsEveryEarlierOneWhole) {
    const Fixture f = prepare("full_png" + tag());
    ASSERT_EQ(size_t(kFrames), f.pictures.size());
    const size_t total = tmpfsPages(f.pictures);
    // Larger than the 4 KiB stdio buffer: the disk fills during a write, not at the flush.
    ASSERT_GT(f.pictures.begin()->second.size(), 8192u);

    const fs::path mount = f.root / "mnt", result = f.root / "result";
    fs::create_directories(f.root / "setup");
    std::string output;
    const int status = run(inSmallTmpfs(GetParam(), std::to_string(total / 2 * 4) + "k", mount, result,
                                        f.root / "setup", renderCommand(f.input, mount / "out")),
                           &output);
    EXPECT_EQ(1, status) << output;
    const auto written = fileContents(result / "out");
    for (const auto& [name, bytes] : written)
        EXPECT_EQ(1u, f.pictures.count(name)) << "left behind: " << name;
    ASSERT_GE(written.size(), 1u) << output;
    ASSERT_LT(written.size(), size_t(kFrames)) << output;
    for (int k = 1; k <= int(written.size()); ++k) {
        const std::string name = pngName(k);
        ASSERT_EQ(1u, written.count(name)) << name; // in order
        EXPECT_TRUE(written.at(name) == f.pictures.at(name)) << name;
        EXPECT_TRUE(samePicture(f.reference / "out" / name, result / "out" / name)) << name;
    }
    // sph_render stops at the first picture it cannot write, and says which and why.
    EXPECT_EQ("sph_render: " + (mount / "out" / pngName(int(written.size()) + 1)).string() +
                  ": cannot write PNG: No space left on device\n",
              ownLines(output))
        << output;
    fs::remove_all(f.root);
}

TEST_P(SphRenderOutputs, AFullDiskFailsTheVideoAndKeepsThePictures) {
    const Fixture f = prepare("full_mp4" + tag(), true);
    ASSERT_EQ(size_t(kFrames), f.pictures.size());
    const size_t video = fs::file_size(f.reference / "v.mp4");
    const size_t total = tmpfsPages(f.pictures);
    ASSERT_GE(tmpfsPages(video), 2u) << "video too small for the test";
    std::string output;

    // Room for every picture and half of the video (ffmpeg writes it once the last frame is in).
    const fs::path mount = f.root / "mnt", result = f.root / "result";
    fs::create_directories(f.root / "setup");
    const int status =
        run(inSmallTmpfs(GetParam(), std::to_string((total + tmpfsPages(video) / 2) * 4) + "k", mount, result,
                         f.root / "setup",
                         renderCommand(f.input, mount / "out",
                                       " --video " + quote((mount / "v.mp4").string()))),
            &output);
    EXPECT_EQ(1, status) << output;
    // ffmpeg's own message says why; ours names the video.
    EXPECT_NE(std::string::npos, output.find("No space left on device")) << output;
    EXPECT_NE(std::string::npos,
              output.find("sph_render: " + (mount / "v.mp4").string() + ": ffmpeg failed"))
        << output;
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(result))
        names.push_back(entry.path().filename().string());
    EXPECT_EQ(std::vector<std::string>{"out"}, names) << "no video, no temporary";
    const auto written = fileContents(result / "out");
    EXPECT_EQ(size_t(kFrames), written.size());
    for (int k = 1; k <= kFrames; ++k) {
        const std::string name = pngName(k);
        EXPECT_TRUE(samePicture(f.reference / "out" / name, result / "out" / name)) << name;
    }
    fs::remove_all(f.root);
}

TEST_P(SphRenderOutputs, AReadOnlyFolderIsAClearErrorAndChangesNothing) {
    const Fixture f = prepare("readonly" + tag());
    // An earlier run's pictures are there; a second run must fail without touching them.
    const fs::path setup = f.reference, mount = f.root / "mnt", result = f.root / "result";
    std::string output;
    const int status = run(
        inSmallTmpfs(GetParam(), "ro", mount, result, setup, renderCommand(f.input, mount / "out")), &output);
    EXPECT_EQ(1, status) << output;
    EXPECT_EQ("sph_render: " + (mount / "out" / pngName(1)).string() +
                  ": cannot write PNG: Read-only file system\n",
              ownLines(output))
        << output;
    EXPECT_TRUE(fileContents(result / "out") == f.pictures);

    // Nor can a new folder be made there.
    const int missing = run(
        inSmallTmpfs(GetParam(), "ro", mount, f.root / "result2", setup, renderCommand(f.input, mount / "new")),
        &output);
    EXPECT_EQ(1, missing) << output;
    EXPECT_EQ("sph_render: " + (mount / "new").string() +
                  ": cannot create the output folder: Read-only file system\n",
              ownLines(output))
        << output;
    EXPECT_FALSE(fs::exists(f.root / "result2/new"));
    fs::remove_all(f.root);
}

INSTANTIATE_TEST_SUITE_P(Disks, SphRenderOutputs, ::testing::ValuesIn(sph::test::kSmallDisks),
                         [](const auto& param) { return sph::test::smallDiskName(param.param); });
