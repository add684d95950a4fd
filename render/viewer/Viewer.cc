#include "Viewer.h"

#include "MeshStream.h"

#include "render/Errors.h"
#include "render/Image.h"
#include "render/Obstacles.h"
#include "render/Whitewater.h"
#include "render/Offscreen.h"
#include "render/Sequence.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <mutex>

namespace sph {
namespace render {

const char* const kViewerControls =
    "Controls: left drag orbits, right or middle drag pans, scroll zooms, space pauses,\n"
    "left/right arrows step one frame, W toggles wireframe, R reframes, Q or Esc quits.";

namespace {

std::string gGlfwError; // last GLFW error; GLFW reports errors through a C callback

void onGlfwError(int code, const char* description) {
    gGlfwError = std::string(description) + " (GLFW error " + std::to_string(code) + ")";
}

/// GLFW's init/terminate as a scope.
struct GlfwSession {
    GlfwSession() {
        glfwSetErrorCallback(onGlfwError);
        if (!glfwInit()) {
            throw GlError("cannot open a window: " + gGlfwError +
                          "; is DISPLAY set? (with no display, run under xvfb-run)");
        }
    }
    ~GlfwSession() { glfwTerminate(); }
};

using Clock = std::chrono::steady_clock;

/// Everything the input callbacks change.
struct Player {
    Camera camera;
    bool cameraMoved = false; // the user took the camera: stop reframing it automatically
    bool paused = false;
    bool wireframe = false;
    long step = 0; // frames to step by from the keyboard
    bool reframe = false;
    bool dirty = true; // something changed: draw again
    int dragButton = -1;
    double lastX = 0, lastY = 0;
};

Player& player(GLFWwindow* window) {
    return *static_cast<Player*>(glfwGetWindowUserPointer(window));
}

void onKey(GLFWwindow* window, int key, int, int action, int) {
    if (action != GLFW_PRESS && action != GLFW_REPEAT)
        return;
    Player& p = player(window);
    switch (key) {
    case GLFW_KEY_SPACE:
        if (action == GLFW_PRESS)
            p.paused = !p.paused;
        break;
    case GLFW_KEY_RIGHT:
        p.paused = true;
        ++p.step;
        break;
    case GLFW_KEY_LEFT:
        p.paused = true;
        --p.step;
        break;
    case GLFW_KEY_W:
        if (action == GLFW_PRESS)
            p.wireframe = !p.wireframe;
        break;
    case GLFW_KEY_R:
        p.reframe = true;
        p.cameraMoved = false;
        break;
    case GLFW_KEY_Q:
    case GLFW_KEY_ESCAPE:
        glfwSetWindowShouldClose(window, GLFW_TRUE);
        break;
    default:
        return;
    }
    p.dirty = true;
}

void onMouseButton(GLFWwindow* window, int button, int action, int) {
    Player& p = player(window);
    if (action == GLFW_PRESS && p.dragButton < 0) {
        p.dragButton = button;
        glfwGetCursorPos(window, &p.lastX, &p.lastY);
    } else if (action == GLFW_RELEASE && button == p.dragButton) {
        p.dragButton = -1;
    }
}

void onCursor(GLFWwindow* window, double x, double y) {
    Player& p = player(window);
    if (p.dragButton < 0)
        return;
    int width = 1, height = 1;
    glfwGetWindowSize(window, &width, &height);
    const float dx = float(x - p.lastX), dy = float(y - p.lastY);
    p.lastX = x;
    p.lastY = y;
    if (p.dragButton == GLFW_MOUSE_BUTTON_LEFT) {
        p.camera.orbit(-0.4f * dx, 0.4f * dy);
    } else {
        p.camera.pan(-dx / float(std::max(height, 1)), dy / float(std::max(height, 1)));
    }
    p.cameraMoved = true;
    p.dirty = true;
}

void onScroll(GLFWwindow* window, double, double yOffset) {
    Player& p = player(window);
    p.camera.zoom(std::pow(0.9f, float(yOffset)));
    p.cameraMoved = true;
    p.dirty = true;
}

void onResize(GLFWwindow* window, int, int) {
    player(window).dirty = true;
}

} // namespace

ViewerResult runViewer(const ViewerOptions& options) {
    if (!(options.fps > 0.0))
        throw RenderError("frame rate must be positive");
    std::string note;
    std::vector<FrameFile> frames = listFrames(options.inputs, &note);
    const size_t frameCount = frames.size();
    // Messages about the whole sequence name the folder, or the first file of a list.
    const std::string where = options.inputs.size() == 1 ? options.inputs[0] : frames[0].path;
    const std::string noneLoaded =
        "none of the " + std::to_string(frameCount) + " frames could be loaded";

    std::mutex logMutex;
    const auto log = [&logMutex](const std::string& message) {
        std::lock_guard<std::mutex> lock(logMutex);
        std::cerr << "sph_view: " << message << std::endl;
    };
    if (!note.empty())
        log(note);
    std::error_code ec;
    if (options.obstacles.empty() && options.inputs.size() == 1 &&
        std::filesystem::is_directory(options.inputs[0], ec) &&
        !listFilesIn(options.inputs[0], isObstacleMeshName).empty()) {
        log(options.inputs[0] + ": holds obstacle meshes too; --obstacles " + options.inputs[0] +
            " draws them");
    }
    // Each frame's obstacle mesh, all found before a window opens: one for every frame is
    // loaded now, changing ones stream beside the frames.
    const ObstacleFiles obstacleFiles = ObstacleFiles::resolve(options.obstacles);
    std::vector<FrameFile> obstacleFrames;
    bool stillObstacles = true;
    for (size_t i = 0; !obstacleFiles.empty() && i < frameCount; ++i) {
        obstacleFrames.push_back(frameFileOf(obstacleFiles.pathFor(frames[i])));
        stillObstacles = stillObstacles && obstacleFrames.back().path == obstacleFrames[0].path;
    }
    Mesh still;
    if (!obstacleFrames.empty() && stillObstacles)
        still = loadObstacleMesh(obstacleFrames[0].path);
    const size_t lookahead = options.preload ? 0 : options.lookahead;
    std::unique_ptr<MeshStream> obstacles;
    if (!obstacleFrames.empty() && !stillObstacles)
        obstacles = std::make_unique<MeshStream>(std::move(obstacleFrames), lookahead,
                                                 std::function<void(const std::string&)>(),
                                                 loadObstacleMesh);
    // An obstacle mesh that does not load stops the player (a broken fluid frame is skipped).
    const auto obstacleFailed = [&obstacles](size_t index) {
        throw RenderError(obstacles->error(index));
    };

    // Each frame's whitewater, all read before a window opens (a few thousand points a frame).
    std::vector<WhitewaterCloud> whitewater;
    if (!options.whitewater.empty())
        for (const std::string& path : whitewaterPaths(options.whitewater, frames))
            whitewater.push_back(loadWhitewater(path));
    const auto uploadWhitewater = [&](Renderer& r, size_t index, const Bounds& scene) {
        if (!whitewater.empty())
            r.setWhitewater(whitewater[index].positions, whitewater[index].kinds,
                            whitewaterRadius(options.whitewaterRadius, scene));
    };

    const VdbMeshing vdb = options.vdb;
    MeshStream stream(std::move(frames), lookahead, log,
                      [vdb](const std::string& path) { return loadFrame(path, vdb); });
    if (options.preload) {
        if (obstacles) {
            obstacles->waitAll();
            for (size_t i = 0; i < frameCount; ++i) {
                MeshStream::State state;
                obstacles->get(i, state);
                if (state == MeshStream::State::Broken)
                    obstacleFailed(i);
            }
        }
        stream.waitAll();
        if (stream.brokenCount() == frameCount)
            throw SequenceError(where, noneLoaded);
    }

    GlfwSession glfw;
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_SAMPLES, options.samples > 1 ? options.samples : 0);
    GLFWwindow* window =
        glfwCreateWindow(options.width, options.height, "sph_view", nullptr, nullptr);
    if (!window) {
        throw GlError("cannot open an OpenGL 3.3 core window: " + gGlfwError);
    }
    struct WindowGuard {
        GLFWwindow* w;
        ~WindowGuard() { glfwDestroyWindow(w); }
    } windowGuard{window};
    glfwMakeContextCurrent(window);
    glfwSwapInterval(1);

    Player p;
    glfwSetWindowUserPointer(window, &p);
    glfwSetKeyCallback(window, onKey);
    glfwSetMouseButtonCallback(window, onMouseButton);
    glfwSetCursorPosCallback(window, onCursor);
    glfwSetScrollCallback(window, onScroll);
    glfwSetFramebufferSizeCallback(window, onResize);

    Renderer renderer;
    renderer.setObstacles(still);
    if (options.samples > 1)
        glEnable(GL_MULTISAMPLE);
    Bounds floorBounds;

    const double period = 1.0 / options.fps;
    size_t current = 0;             // frame index being shown (or waited for)
    size_t shownIndex = frameCount; // frame uploaded to the GPU
    long shown = 0;                 // frames shown so far
    long wanted = 1, displayed = 0; // advances asked for / done (one mesh may loop on itself)
    Clock::time_point start, nextAdvance;
    bool started = false;
    std::deque<Clock::time_point> advances; // for the measured rate in the title
    Image lastPicture;
    const auto seek = [&](size_t index) {
        stream.seek(index);
        if (obstacles)
            obstacles->seek(index);
    };
    seek(current);

    const auto advance = [&](long by) {
        // Next frame in the given direction; broken ones are passed over.
        for (size_t tries = 0; tries < frameCount; ++tries) {
            current = (current + frameCount + size_t(by % long(frameCount))) % frameCount;
            MeshStream::State state;
            stream.get(current, state);
            if (state != MeshStream::State::Broken)
                break;
        }
        seek(current);
        ++wanted;
    };

    while (!glfwWindowShouldClose(window)) {
        const Clock::time_point now = Clock::now();
        MeshStream::State state;
        std::shared_ptr<const Mesh> mesh = stream.get(current, state);
        if (state == MeshStream::State::Broken) {
            if (stream.brokenCount() == frameCount)
                throw SequenceError(where, noneLoaded);
            advance(p.step < 0 ? -1 : 1);
            continue;
        }
        std::shared_ptr<const Mesh> obstacleMesh;
        if (obstacles && mesh) {
            MeshStream::State obstacleState;
            obstacleMesh = obstacles->get(current, obstacleState);
            if (obstacleState == MeshStream::State::Broken)
                obstacleFailed(current);
            if (!obstacleMesh)
                mesh = nullptr; // shown when both are there
        }
        if (mesh && displayed != wanted) {
            if (shownIndex != current) {
                renderer.setMesh(*mesh);
                if (obstacleMesh)
                    renderer.setObstacles(*obstacleMesh);
                Bounds scene = stream.bounds();
                scene.add(options.container);
                uploadWhitewater(renderer, current, scene);
            }
            shownIndex = current;
            displayed = wanted;
            ++shown;
            advances.push_back(now);
            while (!advances.empty() && now - advances.front() > std::chrono::seconds(1)) {
                advances.pop_front();
            }
            if (!started) {
                started = true;
                start = now;
                nextAdvance = now;
            }
            p.dirty = true;
        }

        // The camera follows the bounds seen so far until the user moves it.
        Bounds seen = stream.bounds();
        seen.add(still.bounds);
        seen.add(options.container);
        if (obstacles && !seen.empty())
            seen.add(obstacles->bounds());
        if (!seen.empty() && (seen.min != floorBounds.min || seen.max != floorBounds.max)) {
            floorBounds = seen;
            renderer.setFloor(floorBounds);
            // Beams 0.3% of the container's diagonal either side of its edges.
            renderer.setContainer(options.container,
                                  0.003f * (options.container.max - options.container.min).norm());
            if (!p.cameraMoved)
                p.reframe = true;
            p.dirty = true;
        }
        int fbWidth = 0, fbHeight = 0;
        glfwGetFramebufferSize(window, &fbWidth, &fbHeight);
        if (p.reframe && !floorBounds.empty() && fbHeight > 0) {
            p.camera.frame(floorBounds, float(fbWidth) / float(fbHeight));
            p.reframe = false;
            p.dirty = true;
        }

        if (p.dirty && fbWidth > 0 && fbHeight > 0 && shownIndex < frameCount) {
            RenderSettings look = options.look;
            look.wireframe = look.wireframe != p.wireframe;
            renderer.draw(p.camera, fbWidth, fbHeight, look);
            if (!options.screenshot.empty()) {
                glReadBuffer(GL_BACK);
                lastPicture = readPixels(fbWidth, fbHeight);
            }
            glfwSwapBuffers(window);
            p.dirty = false;
            char title[512];
            std::snprintf(title, sizeof(title),
                          "sph_view: %s  frame %ld (%zu/%zu)  %.1f/%.1f fps%s",
                          stream.frame(shownIndex).stem.c_str(), stream.frame(shownIndex).number,
                          shownIndex + 1, frameCount, double(advances.size()), options.fps,
                          p.paused ? "  [paused]" : "");
            glfwSetWindowTitle(window, title);
        }

        const bool framesDone = options.exitAfterFrames >= 0 && shown >= options.exitAfterFrames;
        const bool timeDone =
            options.exitAfterSeconds >= 0 && started &&
            std::chrono::duration<double>(now - start).count() >= options.exitAfterSeconds;
        if ((framesDone || timeDone) && !p.dirty)
            break;

        // What to do next: step from the keyboard, play on, or wait for the loader.
        if (p.step != 0) {
            advance(p.step);
            p.step = 0;
        } else if (!p.paused && started && displayed == wanted && now >= nextAdvance) {
            nextAdvance +=
                std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period));
            if (nextAdvance < now)
                nextAdvance = now; // fell behind: don't rush to catch up
            advance(1);
        }
        if (displayed != wanted || !started) {
            glfwPollEvents();
            if (!mesh) // waiting for the loader (the frame or its obstacles)
                std::this_thread::sleep_for(std::chrono::milliseconds(2));
        } else if (p.paused) {
            glfwWaitEventsTimeout(0.25);
        } else {
            const double wait = std::chrono::duration<double>(nextAdvance - Clock::now()).count();
            if (wait > 0) {
                glfwWaitEventsTimeout(wait);
            } else {
                glfwPollEvents();
            }
        }
    }
    if (!options.screenshot.empty()) {
        if (lastPicture.width == 0) {
            throw ImageError(options.screenshot, "no frame was drawn to take a screenshot of");
        }
        writePng(options.screenshot, lastPicture);
    }
    return {shown, stream.brokenCount()};
}

} // namespace render
} // namespace sph
