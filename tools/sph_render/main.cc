/// @file main.cc  sph_render: renders a folder of meshes, one a frame, to PNGs (and an MP4)
/// with no display, through EGL. Only parses arguments and reports errors.

#include <render/Errors.h>
#include <render/Options.h>
#include <render/RenderSequence.h>
#include <cluster/Processes.h>
#include <sph/Version.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <optional>
#include <sstream>
#include <set>
#include <string>
#include <vector>

namespace {

/// Every process's pictures, skipped meshes, whitewater and obstacles, on the first process
/// in the sequence's order (the others get theirs back unchanged).
sph::render::SequenceRenderResult gatherResults(const sph::cluster::Processes& processes,
                                                const sph::render::SequenceRenderResult& mine) {
    // One line a record, tab-separated: "p INDEX PATH", "s MESSAGE", "o PATH", "w COUNT",
    // "r COUNT" (the paths and messages hold no newline: they come from file names and our
    // own messages, which are one line).
    std::ostringstream text;
    for (const auto& [index, path] : mine.pictures)
        text << "p\t" << index << "\t" << path << "\n";
    for (const std::string& message : mine.skipped)
        text << "s\t" << message << "\n";
    for (const std::string& path : mine.obstacleFiles)
        text << "o\t" << path << "\n";
    text << "w\t" << mine.whitewaterParticles << "\n";
    const std::vector<std::string> parts = processes.gather(text.str());
    if (!processes.first())
        return mine;
    sph::render::SequenceRenderResult all = mine;
    all.pictures.clear();
    all.skipped.clear();
    all.obstacleFiles.clear();
    all.whitewaterParticles = 0;
    std::set<std::string> skipped; // a mesh none could load is skipped by every process
    for (const std::string& part : parts) {
        std::istringstream lines(part);
        std::string line;
        while (std::getline(lines, line)) {
            const std::string body = line.substr(2);
            if (line[0] == 'p') {
                const size_t tab = body.find('\t');
                all.pictures.emplace_back(std::stoul(body.substr(0, tab)), body.substr(tab + 1));
            } else if (line[0] == 's') {
                if (skipped.insert(body).second)
                    all.skipped.push_back(body);
            } else if (line[0] == 'o') {
                all.obstacleFiles.push_back(body);
            } else if (line[0] == 'w') {
                all.whitewaterParticles += std::stoul(body);
            }
        }
    }
    std::sort(all.pictures.begin(), all.pictures.end());
    all.rendered = static_cast<int>(all.pictures.size());
    std::sort(all.obstacleFiles.begin(), all.obstacleFiles.end());
    return all;
}

} // namespace

int main(int argc, char** argv) {
    using namespace sph::render;
    CLI::App app{"Renders a folder of meshes (one a frame, e.g. dam_0001.ply, dam_0002.ply ...) "
                 "to one PNG per mesh, with Phong shading over a floor and one camera framed on "
                 "the whole sequence. Needs no display (EGL).",
                 "sph_render"};
    app.set_version_flag("--version", std::string("sph_render ") + sph::kVersion);
    std::string input, output, size = "1280x720", camera, eye, target, video, color, background,
                               obstacleColor, container, look = "phong", whitewater;
    float whitewaterSize = 0.0f;
    std::vector<std::string> obstacles;
    double fps = 30.0;
    float alpha = 1.0f, fov = 40.0f;
    int samples = 4;
    bool noFloor = false, quiet = false;
    app.add_option("meshes", input,
                   "Folder of meshes (.ply, .obj, .stl, .off), ordered by the "
                   "frame number in their names")
        ->required();
    app.add_option("-o,--output", output,
                   "Folder for the PNGs (created if missing); "
                   "dam_0007.ply -> OUTPUT/dam_0007.png")
        ->required();
    app.add_option("--size", size, "Picture size WIDTHxHEIGHT")->capture_default_str();
    app.add_option("--camera", camera,
                   "AZIMUTH,ELEVATION[,DISTANCE]: degrees around +y (0 looks "
                   "from +z), degrees above the horizon, distance to the "
                   "target (default: framed on the sequence; 30,25)");
    app.add_option("--eye", eye, "X,Y,Z: eye position, replaces --camera");
    app.add_option("--target", target, "X,Y,Z: point looked at (default: centre of the bounds)");
    app.add_option("--fov", fov, "Vertical field of view, degrees")
        ->capture_default_str()
        ->check(CLI::Range(1.0f, 170.0f));
    app.add_option("--video", video, "Also make this MP4 (ffmpeg, libx264, yuv420p)");
    app.add_option("--fps", fps, "Video frame rate")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    app.add_option("--color", color, "R,G,B object colour in [0,1] (default 0.2,0.45,0.85)");
    app.add_option("--obstacles", obstacles,
                   "The obstacles sph_sim wrote beside the frames, drawn with the fluid: one mesh "
                   "for every frame (DIR/dam_obstacles.ply), or a folder or a list of numbered "
                   "ones (DIR/dam_obstacles_0007.ply goes with dam_0007.ply); every frame must "
                   "have its own");
    app.add_option("--container", container,
                   "The container to draw as an outline, framed with the meshes, the floor at "
                   "its bottom: the scene file (its container.min and max) or "
                   "MINX,MINY,MINZ,MAXX,MAXY,MAXZ");
    app.add_option("--whitewater", whitewater,
                   "The folder of sph_whitewater's point clouds (DIR/dam_0007.ply goes with "
                   "dam_0007.ply), drawn as white discs (bubbles pale blue) with the water");
    app.add_option("--whitewater-size", whitewaterSize,
                   "Radius of a whitewater disc, scene units (default: 0.6% of the scene's half "
                   "diagonal)")
        ->check(CLI::PositiveNumber);
    app.add_option("--obstacle-color", obstacleColor,
                   "R,G,B obstacle colour in [0,1] (default 0.5,0.5,0.5), opaque");
    app.add_option("--alpha", alpha, "Opacity of the surface, 1 opaque")
        ->capture_default_str()
        ->check(CLI::Range(0.0f, 1.0f));
    app.add_option("--background", background, "R,G,B background colour in [0,1]");
    auto* alphaOption = app.get_option("--alpha");
    app.add_option("--look", look,
                   "phong: the thesis's Phong shading; water: Fresnel reflection of a sky over "
                   "the water's colour, see-through facing the camera (alpha 0.8 unless --alpha)")
        ->check(CLI::IsMember({"phong", "water"}))
        ->capture_default_str();
    app.add_flag("--no-floor", noFloor, "Leave out the checker floor");
    app.add_option("--samples", samples, "Multisampling (0 for none)")
        ->capture_default_str()
        ->check(CLI::Range(0, 16));
    app.add_flag("-q,--quiet", quiet, "Print only errors");
    std::optional<sph::cluster::Processes> processes;
    try {
        processes.emplace(argc, argv);
    } catch (const std::exception& e) {
        std::cerr << "sph_render: " << e.what() << "\n";
        return 1;
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        // Every process parses the same arguments: the first one speaks for all.
        return processes->first() ? app.exit(e) : e.get_exit_code();
    }

    bool shared = false; // whether the pictures are being shared out (see sph_surface)
    try {
        SequenceRenderOptions options;
        options.inputFolder = input;
        options.obstacles = obstacles;
        options.whitewater = whitewater;
        options.whitewaterRadius = whitewaterSize;
        if (!container.empty())
            options.container = parseContainer(container, "--container");
        options.outputFolder = output;
        std::tie(options.width, options.height) = parseSize(size, "--size");
        if (!camera.empty()) {
            const std::vector<float> v = parseNumbers(camera, "--camera", 2, 3);
            options.camera.azimuth = v[0];
            options.camera.elevation = v[1];
            if (v.size() == 3) {
                if (!(v[2] > 0.0f))
                    throw RenderError("--camera: distance must be positive");
                options.camera.distance = v[2];
            }
        }
        if (!eye.empty())
            options.camera.eye = parseVector3(eye, "--eye");
        if (!target.empty())
            options.camera.target = parseVector3(target, "--target");
        options.camera.fovY = fov;
        if (!color.empty())
            options.look.color = parseVector3(color, "--color");
        if (!obstacleColor.empty())
            options.look.obstacleColor = parseVector3(obstacleColor, "--obstacle-color");
        if (!background.empty())
            options.look.background = parseVector3(background, "--background");
        options.look.alpha = alpha;
        options.look.water = look == "water";
        if (options.look.water && alphaOption->count() == 0)
            options.look.alpha = 0.8f;
        options.look.floor = !noFloor;
        options.samples = samples;
        options.videoPath = video;
        options.fps = fps;

        // Under mpirun each process draws a share of the pictures; the first one makes the
        // video from all of them once every process is done.
        options.shareCount = processes->size();
        options.shareIndex = processes->rank();
        if (processes->distributed())
            options.videoPath.clear();

        const auto begin = std::chrono::steady_clock::now();
        shared = processes->distributed();
        SequenceRenderResult result = renderSequence(options, [](const std::string& message) {
            std::cerr << "sph_render: " << message << "\n";
        });
        if (processes->distributed()) {
            result = gatherResults(*processes, result);
            if (!processes->first())
                return processes->max(result.skipped.empty() ? 0 : 2);
            int status = result.skipped.empty() ? 0 : 2;
            if (!video.empty()) {
                std::vector<std::string> pictures;
                for (const auto& picture : result.pictures)
                    pictures.push_back(picture.second);
                try {
                    encodeVideo(pictures, video, fps);
                } catch (const std::exception& e) {
                    std::cerr << "sph_render: " << e.what() << std::endl;
                    status = 1;
                }
            }
            status = processes->max(status); // every process ends with the run's status
            if (status == 1)
                return 1;
        }
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
        if (!quiet) {
            std::printf("sph_render: %d pictures in %s (%dx%d, %.1f s, %s)%s%s\n", result.rendered,
                        output.c_str(), options.width, options.height, seconds,
                        result.glDescription.c_str(), video.empty() ? "" : ", video ",
                        video.c_str());
            if (!whitewater.empty())
                std::printf("sph_render: %zu whitewater particles drawn from %s\n",
                            result.whitewaterParticles, whitewater.c_str());
            if (!result.obstacleFiles.empty()) {
                const std::set<std::string> distinct(result.obstacleFiles.begin(),
                                                     result.obstacleFiles.end());
                std::printf(
                    "sph_render: obstacles drawn from %s%s\n", result.obstacleFiles.front().c_str(),
                    distinct.size() == 1
                        ? " in every picture"
                        : (" ... (" + std::to_string(distinct.size()) + " meshes)").c_str());
            }
            if (!result.skipped.empty()) {
                std::printf("sph_render: %zu meshes skipped (see above)\n", result.skipped.size());
            }
        }
        // As sph_surface: 2 when some frames could not be done (each named above).
        return result.skipped.empty() ? 0 : 2;
    } catch (const std::exception& e) {
        // Before the sharing every process meets the same error: the first one reports it.
        // After it, the failure is this process's own, and the others must not wait for it.
        if (processes->first() || shared)
            std::cerr << "sph_render: " << e.what() << std::endl;
        if (shared)
            processes->abort(1);
        return 1;
    }
}
