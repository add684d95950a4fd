#pragma once
/// @file Viewer.h  sph_view's player: a GLFW window (OpenGL 3.3 core) that plays a mesh
/// sequence in a loop with the shared Phong renderer and an orbit camera.

#include "render/Renderer.h"

#include <string>

namespace sph {
namespace render {

/// What sph_view does.
struct ViewerOptions {
    std::string folder;   ///< folder of meshes, one a frame
    bool preload = false; ///< load every mesh before playing (otherwise stream)
    double fps = 30.0;    ///< playback rate, sequence frames per second
    int width = 1280;     ///< window size in screen coordinates
    int height = 720;
    int samples = 4;              ///< multisampling of the window
    long exitAfterFrames = -1;    ///< quit after showing this many frames (< 0: never)
    double exitAfterSeconds = -1; ///< quit after this many seconds of playing (< 0: never)
    std::string screenshot;       ///< PNG of the last frame drawn, written on quitting
    size_t lookahead = 8;         ///< frames loaded ahead while streaming
    RenderSettings look;
};

/// Keys and mouse, as printed by sph_view --help.
extern const char* const kViewerControls;

/// Opens the window and plays until it is closed or an exit-after limit is reached.
/// Broken meshes are reported on stderr and skipped.
/// @throw SequenceError for a bad folder or when no mesh loads; GlError when no window or
///        OpenGL 3.3 core context can be made; ImageError if the screenshot cannot be written.
/// @return the number of frames shown.
long runViewer(const ViewerOptions& options);

} // namespace render
} // namespace sph
