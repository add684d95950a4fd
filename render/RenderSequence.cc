#include "RenderSequence.h"

#include "Errors.h"
#include "Obstacles.h"
#include "Offscreen.h"
#include "Sequence.h"
#include "VideoWriter.h"
#include "Whitewater.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <future>
#include <map>
#include <memory>

namespace fs = std::filesystem;

namespace sph {
namespace render {

Camera sequenceCamera(const Bounds& bounds, float aspect, const CameraOptions& options) {
    Camera camera;
    camera.fovY = options.fovY;
    camera.azimuth = options.azimuth;
    camera.elevation = options.elevation;
    Bounds framed = bounds;
    if (framed.empty()) {
        framed.add(Eigen::Vector3f(-0.5f, -0.5f, -0.5f));
        framed.add(Eigen::Vector3f(0.5f, 0.5f, 0.5f));
    }
    camera.frame(framed, aspect);
    if (options.target)
        camera.target = *options.target;
    if (options.distance)
        camera.distance = *options.distance;
    if (options.eye)
        camera.lookAt(*options.eye, camera.target);
    // Near and far planes must still hold the whole scene seen from wherever the eye went.
    camera.sceneRadius =
        std::max(framed.radius(), (camera.target - framed.center()).norm() + framed.radius());
    return camera;
}

namespace {

struct Loaded {
    std::unique_ptr<Mesh> mesh;
    std::string error;
};

Loaded tryLoad(const std::string& path) {
    Loaded result;
    try {
        result.mesh = std::make_unique<Mesh>(loadMesh(path));
    } catch (const MeshError& e) {
        result.error = e.what();
    }
    return result;
}

} // namespace

SequenceRenderResult renderSequence(const SequenceRenderOptions& options,
                                    const std::function<void(const std::string&)>& log) {
    const auto say = [&log](const std::string& message) {
        if (log)
            log(message);
    };
    const std::vector<FrameFile> frames = listSequence(options.inputFolder);
    if (options.width <= 0 || options.height <= 0) {
        throw RenderError("picture size " + std::to_string(options.width) + "x" +
                          std::to_string(options.height) + " is not positive");
    }
    // Each frame's obstacle mesh, every one found before anything is loaded or written.
    const ObstacleFiles obstacleFiles = ObstacleFiles::resolve(options.obstacles);
    std::vector<std::string> obstaclePaths; // one a frame, none without obstacles
    std::vector<std::string> distinctObstacles;
    std::map<std::string, size_t> obstacleIndex;
    if (!obstacleFiles.empty()) {
        for (const FrameFile& frame : frames) {
            obstaclePaths.push_back(obstacleFiles.pathFor(frame));
            if (obstacleIndex.emplace(obstaclePaths.back(), distinctObstacles.size()).second)
                distinctObstacles.push_back(obstaclePaths.back());
        }
    }

    // Each frame's whitewater, every file found before anything is loaded or written.
    const std::vector<std::string> clouds =
        options.whitewater.empty() ? std::vector<std::string>()
                                   : whitewaterPaths(options.whitewater, frames);

    // Pass 1: bounds of the whole sequence, obstacles included, for one camera and one floor
    // for every frame. A fluid mesh that does not load is skipped, an obstacle mesh is fatal.
    std::vector<Bounds> bounds(frames.size()), obstacleBounds(distinctObstacles.size());
    std::vector<std::string> errors(frames.size());
    std::vector<std::exception_ptr> obstacleErrors(distinctObstacles.size());
    std::unique_ptr<Mesh> stillObstacles; // the one obstacle mesh of every frame, kept
    tbb::parallel_for(size_t(0), frames.size() + distinctObstacles.size(), [&](size_t i) {
        if (i < frames.size()) {
            Loaded loaded = tryLoad(frames[i].path);
            if (loaded.mesh) {
                bounds[i] = loaded.mesh->bounds;
            } else {
                errors[i] = loaded.error;
            }
            return;
        }
        const size_t o = i - frames.size();
        try {
            auto mesh = std::make_unique<Mesh>(loadObstacleMesh(distinctObstacles[o]));
            obstacleBounds[o] = mesh->bounds;
            if (distinctObstacles.size() == 1)
                stillObstacles = std::move(mesh);
        } catch (const RenderError&) {
            obstacleErrors[o] = std::current_exception();
        }
    });
    for (const std::exception_ptr& error : obstacleErrors) {
        if (error)
            std::rethrow_exception(error);
    }
    SequenceRenderResult result;
    std::vector<size_t> good;
    for (size_t i = 0; i < frames.size(); ++i) {
        if (errors[i].empty()) {
            result.bounds.add(bounds[i]);
            if (!obstaclePaths.empty())
                result.bounds.add(obstacleBounds[obstacleIndex.at(obstaclePaths[i])]);
            good.push_back(i);
        } else {
            result.skipped.push_back(errors[i]);
            if (options.shareIndex == 0) // every share finds the same ones: the first says
                say("skipping " + errors[i]);
        }
    }
    if (good.empty()) {
        throw SequenceError(options.inputFolder, "none of the " + std::to_string(frames.size()) +
                                                     " meshes could be loaded");
    }

    result.bounds.add(options.container);

    std::error_code ec;
    fs::create_directories(options.outputFolder, ec);
    if (ec || !fs::is_directory(options.outputFolder)) {
        throw ImageError(options.outputFolder,
                         "cannot create the output folder" + (ec ? ": " + ec.message() : ""));
    }

    OffscreenContext context;
    result.glDescription = context.description();
    Framebuffer target(options.width, options.height, options.samples);
    Renderer renderer;
    renderer.setFloor(result.bounds);
    if (stillObstacles)
        renderer.setObstacles(*stillObstacles);
    result.camera =
        sequenceCamera(result.bounds, float(options.width) / float(options.height), options.camera);
    // Beams about a pixel wide at the target's distance, and never thinner than 0.2% of the
    // container's diagonal.
    if (!options.container.empty()) {
        const float pixel = 2.0f * result.camera.distance *
                            std::tan(0.5f * result.camera.fovY * 3.14159265f / 180.0f) /
                            float(options.height);
        renderer.setContainer(
            options.container,
            std::max(0.6f * pixel, 0.002f * (options.container.max - options.container.min).norm()));
    }
    if (options.shareCount < 1 || options.shareIndex < 0 ||
        options.shareIndex >= options.shareCount)
        throw RenderError("share " + std::to_string(options.shareIndex) + " of " +
                          std::to_string(options.shareCount) + " does not exist");
    if (options.shareCount > 1 && !options.videoPath.empty())
        throw RenderError("a video needs every picture: make it with encodeVideo() once "
                          "every share is drawn");
    std::vector<size_t> mine; // this share's meshes, positions in good
    for (size_t k = size_t(options.shareIndex); k < good.size(); k += size_t(options.shareCount))
        mine.push_back(k);
    std::unique_ptr<VideoWriter> video;
    if (!options.videoPath.empty()) {
        video = std::make_unique<VideoWriter>(options.videoPath, options.width, options.height,
                                              options.fps);
    }

    // Pass 2: load the next mesh (and its obstacles, when they change from frame to frame)
    // while this one is drawn and written.
    struct FrameMeshes {
        Loaded fluid;
        std::unique_ptr<Mesh> obstacles; // null: the ones uploaded already
        WhitewaterCloud whitewater;
    };
    const float radius = whitewaterRadius(options.whitewaterRadius, result.bounds);
    const auto load = [&](size_t m) {
        const size_t k = mine[m];
        FrameMeshes meshes;
        meshes.fluid = tryLoad(frames[good[k]].path);
        if (!obstaclePaths.empty() && !stillObstacles &&
            (m == 0 || obstaclePaths[good[k]] != obstaclePaths[good[mine[m - 1]]])) {
            meshes.obstacles = std::make_unique<Mesh>(loadObstacleMesh(obstaclePaths[good[k]]));
        }
        if (!clouds.empty())
            meshes.whitewater = loadWhitewater(clouds[good[k]]);
        return meshes;
    };
    std::future<FrameMeshes> next;
    if (!mine.empty())
        next = std::async(std::launch::async, load, size_t(0));
    for (size_t m = 0; m < mine.size(); ++m) {
        const size_t k = mine[m];
        FrameMeshes loaded = next.get(); // an obstacle mesh that no longer loads throws here
        if (m + 1 < mine.size()) {
            next = std::async(std::launch::async, load, m + 1);
        }
        const FrameFile& frame = frames[good[k]];
        if (loaded.obstacles)
            renderer.setObstacles(*loaded.obstacles);
        if (!loaded.fluid.mesh) {
            result.skipped.push_back(loaded.fluid.error);
            say("skipping " + loaded.fluid.error);
            continue;
        }
        renderer.setMesh(*loaded.fluid.mesh);
        if (!clouds.empty()) {
            renderer.setWhitewater(loaded.whitewater.positions, loaded.whitewater.kinds, radius);
            result.whitewaterParticles += loaded.whitewater.kinds.size();
        }
        target.bind();
        renderer.draw(result.camera, options.width, options.height, options.look);
        const Image image = target.read();
        const std::string picture = picturePath(options.outputFolder, frame);
        writePng(picture, image);
        result.pictures.emplace_back(good[k], picture);
        if (video)
            video->addFrame(image);
        ++result.rendered;
        if (!obstaclePaths.empty())
            result.obstacleFiles.push_back(obstaclePaths[good[k]]);
    }
    if (video)
        video->finish();
    return result;
}

void encodeVideo(const std::vector<std::string>& pictures, const std::string& videoPath,
                 double fps) {
    if (pictures.empty())
        throw VideoError(videoPath, "no pictures to encode");
    std::unique_ptr<VideoWriter> video;
    for (const std::string& path : pictures) {
        const Image image = readPng(path);
        if (!video) // the size of the first; addFrame() refuses another
            video = std::make_unique<VideoWriter>(videoPath, image.width, image.height, fps);
        video->addFrame(image);
    }
    video->finish();
}

} // namespace render
} // namespace sph
