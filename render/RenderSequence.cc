#include "RenderSequence.h"

#include "Errors.h"
#include "Offscreen.h"
#include "Sequence.h"
#include "VideoWriter.h"

#include <tbb/parallel_for.h>

#include <filesystem>
#include <future>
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

    // Pass 1: bounds of the whole sequence, for one camera and one floor for every frame.
    std::vector<Bounds> bounds(frames.size());
    std::vector<std::string> errors(frames.size());
    tbb::parallel_for(size_t(0), frames.size(), [&](size_t i) {
        Loaded loaded = tryLoad(frames[i].path);
        if (loaded.mesh) {
            bounds[i] = loaded.mesh->bounds;
        } else {
            errors[i] = loaded.error;
        }
    });
    SequenceRenderResult result;
    std::vector<size_t> good;
    for (size_t i = 0; i < frames.size(); ++i) {
        if (errors[i].empty()) {
            result.bounds.add(bounds[i]);
            good.push_back(i);
        } else {
            result.skipped.push_back(errors[i]);
            say("skipping " + errors[i]);
        }
    }
    if (good.empty()) {
        throw SequenceError(options.inputFolder, "none of the " + std::to_string(frames.size()) +
                                                     " meshes could be loaded");
    }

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
    result.camera =
        sequenceCamera(result.bounds, float(options.width) / float(options.height), options.camera);
    std::unique_ptr<VideoWriter> video;
    if (!options.videoPath.empty()) {
        video = std::make_unique<VideoWriter>(options.videoPath, options.width, options.height,
                                              options.fps);
    }

    // Pass 2: load the next mesh while this one is drawn and written.
    std::future<Loaded> next = std::async(std::launch::async, tryLoad, frames[good[0]].path);
    for (size_t k = 0; k < good.size(); ++k) {
        Loaded loaded = next.get();
        if (k + 1 < good.size()) {
            next = std::async(std::launch::async, tryLoad, frames[good[k + 1]].path);
        }
        const FrameFile& frame = frames[good[k]];
        if (!loaded.mesh) {
            result.skipped.push_back(loaded.error);
            say("skipping " + loaded.error);
            continue;
        }
        renderer.setMesh(*loaded.mesh);
        target.bind();
        renderer.draw(result.camera, options.width, options.height, options.look);
        const Image image = target.read();
        writePng(picturePath(options.outputFolder, frame), image);
        if (video)
            video->addFrame(image);
        ++result.rendered;
    }
    if (video)
        video->finish();
    return result;
}

} // namespace render
} // namespace sph
