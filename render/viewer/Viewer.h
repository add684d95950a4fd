#pragma once
/// @file Viewer.h  sph_view's player: a GLFW window (OpenGL 3.3 core) that plays a mesh
/// sequence (or VDB frames, meshed on load) in a loop with the shared Phong renderer and an
/// orbit camera.

#include "Frames.h"

#include "render/Renderer.h"

#include <string>
#include <vector>

namespace sph {
namespace render {

/// What sph_view does.
struct ViewerOptions {
    /// One folder of meshes or VDB frames, or mesh and VDB files (listFrames()).
    std::vector<std::string> inputs;
    VdbMeshing vdb;       ///< how VDB frames are meshed
    /// --obstacles: one mesh for every frame, or a folder or list of numbered obstacle meshes
    /// matched to the frames by number (ObstacleFiles::resolve()); empty: none.
    std::vector<std::string> obstacles;
    /// --container: the scene's box, outlined and framed with the meshes; empty: none.
    Bounds container;
    /// --whitewater: sph_whitewater's folder, DIR/<frame stem>.ply for each frame, drawn as
    /// discs of whitewaterRadius (0: 0.6% of the scene's half diagonal); empty: none.
    std::string whitewater;
    float whitewaterRadius = 0.0f;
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
/// Broken meshes and VDB frames are reported on stderr and skipped; obstacle meshes are drawn
/// with their frames, and one that is missing or cannot be loaded is an error.
/// @throw SequenceError for a bad folder or file list, or when no frame loads; MeshError or
///        RenderError naming an obstacle mesh or whitewater point cloud that is missing or
///        does not load; GlError when
///        no window or OpenGL 3.3 core context can be made; ImageError if the screenshot cannot
///        be written.
/// What a run of the viewer did.
struct ViewerResult {
    long shown = 0;    ///< frames shown
    size_t broken = 0; ///< frames that could not be loaded (each reported on stderr)
};

/// @return the frames shown and the frames that could not be loaded.
ViewerResult runViewer(const ViewerOptions& options);

} // namespace render
} // namespace sph
