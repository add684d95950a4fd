#pragma once
/// @file RenderSequence.h  Headless rendering of a whole mesh sequence to PNGs (and an MP4):
/// the work behind sph_render.

#include "Camera.h"
#include "Renderer.h"

#include <Eigen/Core>

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace sph {
namespace render {

/// Where the camera of a sequence goes. By default it is framed on the bounds of every mesh of
/// the sequence and looks from (azimuth, elevation); each field set here overrides that.
struct CameraOptions {
    float azimuth = 30.0f;                 ///< degrees around +y, 0 looks from +z
    float elevation = 25.0f;               ///< degrees above the horizon
    std::optional<float> distance;         ///< eye to target; unset: fit the bounds
    std::optional<Eigen::Vector3f> target; ///< unset: centre of the bounds
    std::optional<Eigen::Vector3f> eye;    ///< if set, replaces azimuth/elevation/distance
    float fovY = 40.0f;                    ///< vertical field of view, degrees
};

/// The camera for a sequence whose meshes span @a bounds, seen in a picture of @a aspect.
Camera sequenceCamera(const Bounds& bounds, float aspect, const CameraOptions& options);

/// What sph_render does.
struct SequenceRenderOptions {
    std::string inputFolder;  ///< folder of meshes, one a frame
    std::string outputFolder; ///< created if missing; gets <mesh stem>.png per mesh
    /// --obstacles: one mesh for every frame, a folder or a list of numbered obstacle meshes
    /// (ObstacleFiles::resolve()); empty: no obstacles.
    std::vector<std::string> obstacles;
    /// The container (the scene's box) to outline, framed with the meshes and with the floor
    /// at its bottom; empty: none.
    Bounds container;
    /// --whitewater: the folder of sph_whitewater's point clouds, DIR/<mesh stem>.ply for each
    /// fluid mesh, drawn as discs of whitewaterRadius (scene units; 0: 0.6% of the scene's
    /// half diagonal); empty: none.
    std::string whitewater;
    float whitewaterRadius = 0.0f;
    int width = 1280;
    int height = 720;
    int samples = 4; ///< multisampling
    CameraOptions camera;
    RenderSettings look;
    std::string videoPath; ///< empty: no video
    double fps = 30.0;     ///< video frame rate
    /// One share of the work among several processes (mpirun): this one draws the k-th
    /// loadable mesh for k % shareCount == shareIndex, with the camera and floor every share
    /// frames alike on the whole sequence, so that the pictures do not depend on the sharing.
    /// A video needs every picture: with shares, make it afterwards with encodeVideo().
    int shareCount = 1;
    int shareIndex = 0;
};

/// What happened.
struct SequenceRenderResult {
    int rendered = 0;                 ///< PNGs written
    std::vector<std::string> skipped; ///< one message per mesh that could not be loaded
    Bounds bounds;                    ///< of every mesh that loaded, obstacles included
    Camera camera;                    ///< the camera used for every frame
    std::string glDescription;        ///< GL renderer and version
    /// The obstacle mesh drawn in each picture, in the order rendered (empty without obstacles).
    std::vector<std::string> obstacleFiles;
    size_t whitewaterParticles = 0; ///< drawn, summed over the pictures
    /// Each picture written: its mesh's position in the sequence, and its path.
    std::vector<std::pair<size_t, std::string>> pictures;
};

/// Renders every mesh of options.inputFolder with one fixed camera into options.outputFolder
/// (PNGs written atomically), and pipes the frames to ffmpeg when a video is asked for.
/// Meshes that cannot be loaded are reported through @a log and skipped. With obstacles, each
/// frame's obstacle mesh is drawn with it, and the camera and floor are framed on both (and on
/// the container, when one is given).
/// @throw SequenceError for a bad input folder or obstacles path, or when no mesh loads;
///        MeshError naming an obstacle mesh that is missing or cannot be loaded (before
///        anything is written), or a whitewater point cloud that is missing or cannot be
///        read; ImageError, GlError, VideoError for failures writing the
///        results.
SequenceRenderResult renderSequence(const SequenceRenderOptions& options,
                                    const std::function<void(const std::string&)>& log = {});

/// Encodes the PNGs @a pictures, in that order, into the MP4 @a videoPath at @a fps (what
/// renderSequence does with options.videoPath, for pictures drawn by several processes).
/// @throw ImageError for a picture that cannot be read; VideoError for one of another size
///        than the first, or when ffmpeg fails.
void encodeVideo(const std::vector<std::string>& pictures, const std::string& videoPath,
                 double fps);

} // namespace render
} // namespace sph
