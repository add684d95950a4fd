#include "TestMeshes.h"

#include <render/Errors.h>
#include <render/Image.h>
#include <render/Options.h>
#include <render/RenderSequence.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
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

namespace {

const Eigen::Vector3f kObstacleColour(0.6f, 0.3f, 0.15f); // R = 2 G = 4 B when lit

/// Where makeSequence()'s frame @a frame has its obstacle: a box moving along +x in front of
/// the spheres, 0.3 m wide.
Eigen::Vector3f obstacleCentre(int frame) {
    return Eigen::Vector3f(-0.8f + 0.04f * float(frame), 0.15f, 0.5f);
}

/// sph_sim's names for the obstacles of makeSequence()'s frames 5, 7 (whose fluid mesh is
/// broken), 10 and 15, in a folder of their own.
std::string makeObstacles() {
    const std::string folder = test::makeTempFolder("obstacles");
    for (int frame : {5, 7, 10, 15}) {
        char name[64];
        std::snprintf(name, sizeof(name), "/dam_obstacles_%04d.ply", frame);
        const Eigen::Vector3f c = obstacleCentre(frame), h = Eigen::Vector3f::Constant(0.15f);
        test::writeMesh(folder + name, test::makeBox(c - h, c + h));
    }
    return folder;
}

/// Centroid of the pixels of the obstacle's hue, and how many there are.
std::pair<Eigen::Vector2f, size_t> obstaclePixels(const Image& image) {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    size_t n = 0;
    for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < image.width; ++x) {
            const uint8_t* p = image.at(x, y);
            if (p[0] >= 10 && std::abs(2.0 * p[1] - p[0]) <= 2.0 &&
                std::abs(4.0 * p[2] - p[0]) <= 4.0) {
                sum += Eigen::Vector2d(x + 0.5, y + 0.5);
                ++n;
            }
        }
    }
    return {n ? Eigen::Vector2f((sum / double(n)).cast<float>()) : Eigen::Vector2f(-1, -1), n};
}

SequenceRenderOptions obstacleOptions(const std::string& input, const std::string& output,
                                      const std::vector<std::string>& obstacles) {
    SequenceRenderOptions options;
    options.inputFolder = input;
    options.outputFolder = output;
    options.obstacles = obstacles;
    options.width = 320;
    options.height = 240;
    options.samples = 0;
    options.look.obstacleColor = kObstacleColour;
    return options;
}

} // namespace

TEST(RenderSequence, NumberedObstaclesAreMatchedToTheFramesByNumber) {
    const std::string input = makeSequence();
    const std::string obstacles = makeObstacles();
    const std::string output = test::makeTempFolder("withobstacles");
    const SequenceRenderResult result = renderSequence(obstacleOptions(input, output, {obstacles}));
    EXPECT_EQ(3, result.rendered);
    EXPECT_EQ((std::vector<std::string>{obstacles + "/dam_obstacles_0005.ply",
                                        obstacles + "/dam_obstacles_0010.ply",
                                        obstacles + "/dam_obstacles_0015.ply"}),
              result.obstacleFiles);
    // The camera is framed on the obstacles too: the box of frame 5 reaches further left and
    // the boxes nearer than any sphere (frame 7, whose fluid mesh is broken, is not drawn).
    EXPECT_NEAR(-0.75f, result.bounds.min.x(), 1e-5f);
    EXPECT_NEAR(0.65f, result.bounds.max.z(), 1e-5f);
    EXPECT_NEAR(-0.3f, result.bounds.min.z(), 1e-5f);
    EXPECT_NEAR(-0.05f, result.bounds.min.y(), 1e-5f);
    EXPECT_TRUE(result.camera.target.isApprox(result.bounds.center(), 1e-5f));

    // Each picture shows its own frame's box where the camera projects it, and no other.
    const int frames[] = {5, 10, 15};
    for (int frame : frames) {
        char name[32];
        std::snprintf(name, sizeof(name), "/dam_%04d.png", frame);
        const auto [at, count] = obstaclePixels(readPng(output + name));
        ASSERT_GT(count, 200u) << name;
        for (int other : frames) {
            const Eigen::Vector2f projected =
                result.camera.project(obstacleCentre(other), 320, 240);
            if (other == frame) {
                EXPECT_LT((at - projected).norm(), 3.0f)
                    << name << ": centroid " << at.transpose() << ", box projects to "
                    << projected.transpose();
            } else {
                EXPECT_GT((at - projected).norm(), 10.0f) << name << " shows frame " << other;
            }
        }
    }

    // One mesh for every frame: the same box, at the same place, in every picture.
    const std::string still = test::makeTempFolder("stillobstacle");
    const SequenceRenderResult once =
        renderSequence(obstacleOptions(input, still, {obstacles + "/dam_obstacles_0010.ply"}));
    EXPECT_EQ(std::vector<std::string>(3, obstacles + "/dam_obstacles_0010.ply"),
              once.obstacleFiles);
    const auto first = obstaclePixels(readPng(still + "/dam_0005.png"));
    const auto last = obstaclePixels(readPng(still + "/dam_0015.png"));
    EXPECT_GT(first.second, 200u);
    EXPECT_LT((first.first - once.camera.project(obstacleCentre(10), 320, 240)).norm(), 3.0f);
    EXPECT_LT((first.first - last.first).norm(), 1.0f);
    fs::remove_all(input);
    fs::remove_all(obstacles);
    fs::remove_all(output);
    fs::remove_all(still);
}

TEST(RenderSequence, AMissingOrBrokenObstacleMeshIsAnErrorBeforeAnythingIsWritten) {
    const std::string input = makeSequence();
    const std::string obstacles = makeObstacles();
    const std::string output = test::makeTempFolder("obstaclefail") + "/renders";
    SequenceRenderOptions options = obstacleOptions(input, output, {obstacles});
    options.videoPath = fs::path(output).parent_path().string() + "/dam.mp4";

    // Frame 10 without its obstacles: the error names the file it should be.
    fs::remove(obstacles + "/dam_obstacles_0010.ply");
    try {
        renderSequence(options);
        FAIL() << "rendered frame 10 without its obstacle mesh";
    } catch (const MeshError& e) {
        EXPECT_EQ(obstacles + "/dam_obstacles_0010.ply: no such obstacle mesh (for frame 10, " +
                      input + "/dam_0010.ply)",
                  std::string(e.what()));
    }
    // Even frame 7, whose fluid mesh is broken, needs its own.
    options.obstacles = {obstacles + "/dam_obstacles_0005.ply",
                         obstacles + "/dam_obstacles_0015.ply"};
    try {
        renderSequence(options);
        FAIL() << "rendered with a list of obstacles that lacks frame 7";
    } catch (const MeshError& e) {
        EXPECT_EQ(obstacles + "/dam_obstacles_0007.ply", e.file());
    }

    // An obstacle mesh that does not load is no skipped frame: nothing is drawn.
    std::ofstream(obstacles + "/dam_obstacles_0010.ply") << "ply\nnot a mesh\n";
    options.obstacles = {obstacles};
    try {
        renderSequence(options);
        FAIL() << "rendered with a broken obstacle mesh";
    } catch (const MeshError& e) {
        EXPECT_EQ(obstacles + "/dam_obstacles_0010.ply", e.file());
        EXPECT_EQ(0u, std::string(e.what()).find(obstacles + "/dam_obstacles_0010.ply: "))
            << e.what();
    }
    // One without faces neither.
    std::ofstream(obstacles + "/dam_obstacles_0010.ply")
        << "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
           "property float z\nelement face 0\nproperty list uchar int vertex_indices\n"
           "end_header\n0 0 0\n";
    try {
        renderSequence(options);
        FAIL() << "rendered with an obstacle mesh without faces";
    } catch (const MeshError& e) {
        EXPECT_EQ(obstacles + "/dam_obstacles_0010.ply: no triangles (an obstacle mesh must "
                              "have faces)",
                  std::string(e.what()));
    }
    // A path that is not there.
    options.obstacles = {obstacles + "/none"};
    try {
        renderSequence(options);
        FAIL() << "rendered with a missing --obstacles path";
    } catch (const SequenceError& e) {
        EXPECT_EQ(obstacles + "/none: no such obstacle mesh or folder", std::string(e.what()));
    }
    EXPECT_FALSE(fs::exists(output));
    EXPECT_FALSE(fs::exists(options.videoPath));
    fs::remove_all(input);
    fs::remove_all(obstacles);
    fs::remove_all(fs::path(output).parent_path());
}

namespace {

const Eigen::Vector3f kContainerColour(0.15f, 0.6f, 0.3f); // G = 4 R = 2 B when lit

/// How many pixels of the container's hue lie within @a radius pixels of @a at.
size_t containerPixelsNear(const Image& image, const Eigen::Vector2f& at, float radius) {
    size_t n = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            const uint8_t* p = image.at(x, y);
            if ((Eigen::Vector2f(x + 0.5f, y + 0.5f) - at).norm() <= radius && p[1] >= 12 &&
                std::abs(4.0 * p[0] - p[1]) <= 6.0 && std::abs(2.0 * p[2] - p[1]) <= 4.0)
                ++n;
        }
    return n;
}

} // namespace

TEST(RenderSequence, TheContainerIsOutlinedAndFramed) {
    const std::string input = makeSequence();
    const std::string output = test::makeTempFolder("container");
    SequenceRenderOptions options = obstacleOptions(input, output, {});
    options.look.containerColor = kContainerColour;
    options.container.add(Eigen::Vector3f(-1.0f, -0.5f, -1.0f));
    options.container.add(Eigen::Vector3f(1.5f, 1.5f, 1.0f));
    const SequenceRenderResult result = renderSequence(options);
    ASSERT_EQ(3, result.rendered);
    // The camera and floor are framed on the container, which holds every sphere.
    EXPECT_TRUE(result.bounds.min.isApprox(options.container.min, 1e-6f));
    EXPECT_TRUE(result.bounds.max.isApprox(options.container.max, 1e-6f));
    const Image picture = readPng(output + "/dam_0005.png");
    // Midpoints of edges in front of everything: the top front edge, the top left edge and
    // the front right post.
    for (const Eigen::Vector3f& edge :
         {Eigen::Vector3f(0.25f, 1.5f, 1.0f), Eigen::Vector3f(-1.0f, 1.5f, 0.0f),
          Eigen::Vector3f(1.5f, 0.5f, 1.0f)}) {
        const Eigen::Vector2f at = result.camera.project(edge, 320, 240);
        EXPECT_GT(containerPixelsNear(picture, at, 2.5f), 0u) << edge.transpose() << " at "
                                                              << at.transpose();
    }
    // Nothing of that hue away from the edges: the middle of the front face is see-through.
    const Eigen::Vector2f face = result.camera.project(Eigen::Vector3f(0.25f, 0.5f, 1.0f), 320, 240);
    EXPECT_EQ(0u, containerPixelsNear(picture, face, 4.0f));
    fs::remove_all(input);
    fs::remove_all(output);
}

TEST(RenderSequence, TheContainerComesFromNumbersOrTheSceneFile) {
    const Bounds numbers = parseContainer("0,0,0,1,2,3", "--container");
    EXPECT_TRUE(numbers.max.isApprox(Eigen::Vector3f(1, 2, 3)));
    const std::string folder = test::makeTempFolder("containerscene");
    const std::string scene = folder + "/scene.json";
    std::ofstream(scene) << R"({"container": {"min": [0, -1, 0], "max": [0.5, 1, 0.25]}})";
    const Bounds fromFile = parseContainer(scene, "--container");
    EXPECT_TRUE(fromFile.min.isApprox(Eigen::Vector3f(0, -1, 0)));
    EXPECT_TRUE(fromFile.max.isApprox(Eigen::Vector3f(0.5f, 1, 0.25f)));
    auto message = [](const std::string& text) -> std::string {
        try {
            parseContainer(text, "--container");
        } catch (const RenderError& e) {
            return e.what();
        }
        return "no error";
    };
    std::ofstream(scene) << R"({"container": {"min": [0, 0, 0], "max": [1, "a", 1]}})";
    EXPECT_EQ("--container: " + scene + ": /container/max: not three finite numbers",
              message(scene));
    std::ofstream(scene) << R"({"container": {"max": [1, 1, 1]}})";
    EXPECT_EQ("--container: " + scene + ": /container/min: missing", message(scene));
    std::ofstream(scene) << "{";
    EXPECT_EQ(0u, message(scene).rfind("--container: " + scene + ": not JSON: ", 0)) << message(scene);
    EXPECT_EQ("--container: " + folder + "/none.json: cannot open the scene file",
              message(folder + "/none.json"));
    EXPECT_EQ("--container: '0,0,0,1,0,1': the container's min is not below its max on every axis",
              message("0,0,0,1,0,1"));
    fs::remove_all(folder);
}
