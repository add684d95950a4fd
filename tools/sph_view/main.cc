/// @file main.cc  sph_view: plays a folder of meshes or VDB frames (meshed on load with our
/// marching cubes), one a frame, as a looping animation in a window with Phong shading. Only
/// parses arguments and reports errors.

#include <render/Errors.h>
#include <render/Options.h>
#include <render/viewer/Viewer.h>
#include <sph/Version.h>

#include <CLI/CLI.hpp>

#include <cstdlib>
#include <iostream>

namespace {

/// "120" -> 120 frames, "2.5s" -> 2.5 seconds.
void parseExitAfter(const std::string& text, sph::render::ViewerOptions& options) {
    const bool seconds = !text.empty() && (text.back() == 's' || text.back() == 'S');
    const std::string number = seconds ? text.substr(0, text.size() - 1) : text;
    char* end = nullptr;
    const double value = std::strtod(number.c_str(), &end);
    if (number.empty() || *end != '\0' || !(value >= 0.0) ||
        (!seconds && value != static_cast<double>(static_cast<long>(value)))) {
        throw sph::render::RenderError("--exit-after: '" + text +
                                       "' is neither a number of frames (e.g. 120) nor of "
                                       "seconds (e.g. 2.5s)");
    }
    if (seconds) {
        options.exitAfterSeconds = value;
    } else {
        options.exitAfterFrames = static_cast<long>(value);
    }
}

} // namespace

int main(int argc, char** argv) {
    using namespace sph::render;
    CLI::App app{"Plays a folder of meshes (one a frame, e.g. dam_0001.ply, dam_0002.ply ...) or "
                 "of VDB frames from sph_sim (dam_0001.vdb ..., meshed on load with our marching "
                 "cubes), or the files given, as a looping animation with Phong shading.\n" +
                     std::string(kViewerControls),
                 "sph_view"};
    app.set_version_flag("--version", std::string("sph_view ") + sph::kVersion);
    ViewerOptions options;
    std::string size = "1280x720", exitAfter, color, obstacleColor;
    app.add_option("frames", options.inputs,
                   "A folder of meshes (.ply, .obj, .stl, .off) or, if it holds none, of VDB "
                   "frames (.vdb), ordered by the frame number in their names; or mesh and VDB "
                   "files, played in the order given")
        ->required();
    app.add_option("--grid", options.vdb.gridName, "VDB frames: the float grid to mesh")
        ->capture_default_str();
    app.add_option("--iso", options.vdb.isoValue,
                   "VDB frames: iso value (default 0.5 for a fog density rho/rho0, 0 for a "
                   "level set)");
    app.add_flag("-p,--preload", options.preload,
                 "Load every mesh before playing (otherwise "
                 "they stream in the background)");
    app.add_option("--fps", options.fps, "Playback rate, frames per second")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    app.add_option("--size", size, "Window size WIDTHxHEIGHT")->capture_default_str();
    app.add_option("--exit-after", exitAfter,
                   "Quit after N frames shown (e.g. 120) or a time "
                   "of playing (e.g. 2.5s)");
    app.add_option("--screenshot", options.screenshot,
                   "Write the last frame drawn to this PNG "
                   "on quitting");
    app.add_option("--color", color, "R,G,B object colour in [0,1]");
    app.add_option("--obstacles", options.obstacles,
                   "The obstacles sph_sim wrote beside the frames, drawn with the fluid: one mesh "
                   "for every frame (DIR/dam_obstacles.ply), or a folder or a list of numbered "
                   "ones (DIR/dam_obstacles_0007.ply goes with dam_0007); every frame must have "
                   "its own");
    app.add_option("--obstacle-color", obstacleColor,
                   "R,G,B obstacle colour in [0,1] (default 0.5,0.5,0.5), opaque");
    app.add_option("--alpha", options.look.alpha, "Opacity of the surface, 1 opaque")
        ->capture_default_str()
        ->check(CLI::Range(0.0f, 1.0f));
    app.add_option("--samples", options.samples, "Multisampling (0 for none)")
        ->capture_default_str()
        ->check(CLI::Range(0, 16));
    bool noFloor = false;
    app.add_flag("--no-floor", noFloor, "Leave out the checker floor");
    std::string container;
    app.add_option("--container", container,
                   "The container to draw as an outline, framed with the meshes: the scene file "
                   "(its container.min and max) or MINX,MINY,MINZ,MAXX,MAXY,MAXZ");
    app.add_option("--whitewater", options.whitewater,
                   "The folder of sph_whitewater's point clouds (DIR/dam_0007.ply goes with "
                   "frame dam_0007), drawn as white discs (bubbles pale blue)");
    app.add_option("--whitewater-size", options.whitewaterRadius,
                   "Radius of a whitewater disc, scene units (default: 0.6% of the scene's half "
                   "diagonal)")
        ->check(CLI::PositiveNumber);
    CLI11_PARSE(app, argc, argv);

    try {
        std::tie(options.width, options.height) = parseSize(size, "--size");
        if (!exitAfter.empty())
            parseExitAfter(exitAfter, options);
        if (!color.empty())
            options.look.color = parseVector3(color, "--color");
        if (!obstacleColor.empty())
            options.look.obstacleColor = parseVector3(obstacleColor, "--obstacle-color");
        options.look.floor = !noFloor;
        if (!container.empty())
            options.container = parseContainer(container, "--container");
        // As sph_surface: 2 when some frames could not be loaded (each named on stderr).
        return runViewer(options).broken == 0 ? 0 : 2;
    } catch (const std::exception& e) {
        std::cerr << "sph_view: " << e.what() << std::endl;
        return 1;
    }
}
