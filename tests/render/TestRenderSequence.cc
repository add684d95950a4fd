#include "TestMeshes.h"

#include <render/Errors.h>
#include <render/Image.h>
#include <render/RenderSequence.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;
using namespace sph::render;

namespace {

std::string run(const std::string& command) {
    std::string out;
    FILE* pipe = ::popen(command.c_str(), "r");
    if (!pipe)
        return out;
    char buffer[256];
    while (std::fgets(buffer, sizeof(buffer), pipe))
        out += buffer;
    ::pclose(pipe);
    return out;
}

/// A sphere falling past the floor: three frames in binary PLY, one broken one.
std::string makeSequence() {
    const std::string folder = test::makeTempFolder("seq");
    for (int k = 1; k <= 3; ++k) {
        char name[64];
        std::snprintf(name, sizeof(name), "/dam_%04d.ply", k * 5);
        test::writeMesh(
            folder + name,
            test::makeSphere(Eigen::Vector3f(0.2f * k, 1.0f - 0.25f * k, 0), 0.3f, 32, 16));
    }
    std::ofstream(folder + "/dam_0007.ply") << "not a mesh\n";
    return folder;
}

} // namespace

TEST(RenderSequence, OnePngPerMeshNamedAfterItAndBrokenMeshesSkipped) {
    const std::string input = makeSequence();
    const std::string output = test::makeTempFolder("out") + "/renders";
    SequenceRenderOptions options;
    options.inputFolder = input;
    options.outputFolder = output;
    options.width = 160;
    options.height = 120;
    std::vector<std::string> messages;
    const SequenceRenderResult result =
        renderSequence(options, [&](const std::string& m) { messages.push_back(m); });

    EXPECT_EQ(3, result.rendered);
    ASSERT_EQ(1u, result.skipped.size());
    EXPECT_NE(std::string::npos, result.skipped[0].find(input + "/dam_0007.ply: "));
    ASSERT_EQ(1u, messages.size());
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(output)) {
        names.push_back(entry.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    EXPECT_EQ((std::vector<std::string>{"dam_0005.png", "dam_0010.png", "dam_0015.png"}), names);

    // One camera for the whole sequence, framed on all of it: the sphere moves across the
    // pictures, and no frame is blank.
    const Image first = readPng(output + "/dam_0005.png");
    const Image last = readPng(output + "/dam_0015.png");
    EXPECT_EQ(160, first.width);
    EXPECT_EQ(120, first.height);
    EXPECT_NE(first.pixels, last.pixels);
    const Eigen::Vector3f all = result.bounds.center();
    EXPECT_TRUE(result.camera.target.isApprox(all, 1e-5f));
    EXPECT_NEAR(-0.05f, result.bounds.min.y(), 1e-5f); // lowest centre 0.25, radius 0.3
    EXPECT_NEAR(1.05f, result.bounds.max.y(), 1e-5f);
    EXPECT_NEAR(0.9f, result.bounds.max.x(), 1e-5f);
    // Far from the spheres the floor looks the same in every frame: the camera did not move.
    EXPECT_EQ(0, std::memcmp(first.at(1, 118), last.at(1, 118), 4));
    EXPECT_EQ(0, std::memcmp(first.at(158, 118), last.at(158, 118), 4));
    fs::remove_all(input);
    fs::remove_all(fs::path(output).parent_path());
}

TEST(RenderSequence, VideoHasEveryFrameAtEvenSize) {
    const std::string input = makeSequence();
    const std::string output = test::makeTempFolder("video");
    SequenceRenderOptions options;
    options.inputFolder = input;
    options.outputFolder = output;
    options.width = 101; // odd: padded to 102x76 for yuv420p
    options.height = 75;
    options.videoPath = output + "/dam.mp4";
    options.fps = 12.0;
    renderSequence(options);
    ASSERT_TRUE(fs::exists(options.videoPath));
    const std::string probe =
        run("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
            "stream=codec_name,pix_fmt,width,height,nb_read_frames -of default=nw=1 '" +
            options.videoPath + "'");
    EXPECT_NE(std::string::npos, probe.find("codec_name=h264")) << probe;
    EXPECT_NE(std::string::npos, probe.find("pix_fmt=yuv420p")) << probe;
    EXPECT_NE(std::string::npos, probe.find("width=102")) << probe;
    EXPECT_NE(std::string::npos, probe.find("height=76")) << probe;
    EXPECT_NE(std::string::npos, probe.find("nb_read_frames=3")) << probe;
    // Nothing half-written left behind.
    for (const auto& entry : fs::directory_iterator(output)) {
        EXPECT_EQ(std::string::npos, entry.path().filename().string().find(".tmp"));
    }
    fs::remove_all(input);
    fs::remove_all(output);
}

TEST(RenderSequence, NoLoadableMeshIsAnErrorNamingTheFolder) {
    const std::string input = test::makeTempFolder("allbroken");
    std::ofstream(input + "/a_0001.obj") << "garbage\n";
    SequenceRenderOptions options;
    options.inputFolder = input;
    options.outputFolder = input + "/out";
    try {
        renderSequence(options);
        FAIL() << "rendered a sequence with no loadable mesh";
    } catch (const SequenceError& e) {
        EXPECT_EQ(input + ": none of the 1 meshes could be loaded", std::string(e.what()));
    }
    EXPECT_FALSE(fs::exists(input + "/out"));
    fs::remove_all(input);
}

TEST(RenderSequence, CameraOptionsOverrideTheFraming) {
    Bounds bounds;
    bounds.add(Eigen::Vector3f(0, 0, 0));
    bounds.add(Eigen::Vector3f(2, 2, 2));
    CameraOptions options;
    options.azimuth = 90.0f;
    options.elevation = 0.0f;
    options.distance = 7.0f;
    Camera camera = sequenceCamera(bounds, 1.0f, options);
    EXPECT_TRUE(camera.eye().isApprox(Eigen::Vector3f(8, 1, 1), 1e-5f));
    options.eye = Eigen::Vector3f(1, 1, -5);
    options.target = Eigen::Vector3f(1, 0, 1);
    camera = sequenceCamera(bounds, 1.0f, options);
    EXPECT_TRUE(camera.eye().isApprox(Eigen::Vector3f(1, 1, -5), 1e-5f));
    EXPECT_TRUE(camera.target.isApprox(Eigen::Vector3f(1, 0, 1)));
}
