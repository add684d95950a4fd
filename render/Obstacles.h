#pragma once
/// @file Obstacles.h  The obstacles drawn with the fluid (--obstacles of sph_render and
/// sph_view): sph_sim's `<stem>_obstacles.ply`, one mesh for every frame, or its numbered
/// `<stem>_obstacles_0001.ply ...`, one a frame, matched to each fluid mesh by the frame number
/// in its name (`dam_0007.ply` gets `dam_obstacles_0007.ply`).

#include "Mesh.h"
#include "Sequence.h"

#include <map>
#include <string>
#include <vector>

namespace sph {
namespace render {

/// True for the name of an obstacle mesh as sph_sim writes them beside the frames:
/// `<stem>_obstacles.<ext>` or `<stem>_obstacles_<digits>.<ext>` with a mesh extension
/// (isMeshFile()). listSequence() leaves these out of a folder's fluid meshes.
bool isObstacleMeshName(const std::string& fileName);

/// The obstacle meshes named by --obstacles, and which one goes with which fluid frame.
class ObstacleFiles {
public:
    /// No obstacles: pathFor() is never asked.
    ObstacleFiles() = default;

    /// From the paths given to --obstacles:
    /// - one mesh file: drawn in every frame;
    /// - one folder: its numbered obstacle meshes (`<stem>_obstacles_NNNN.<ext>`), or, when it
    ///   holds none, its `<stem>_obstacles.<ext>` (drawn in every frame);
    /// - several mesh files: each with a frame number in its name, one a frame.
    /// @throw SequenceError naming the path that is missing, neither a mesh file nor a folder,
    ///        a folder without obstacle meshes, a listed file without a frame number, or the
    ///        second of two listed files for one frame.
    static ObstacleFiles resolve(const std::vector<std::string>& paths);

    /// True when no obstacle mesh was given.
    bool empty() const { return mScenes.empty() && mSingle.empty(); }

    /// The obstacle mesh of the fluid frame @a frame: the one mesh for every frame, or the
    /// numbered one with the frame's number. When the meshes given belong to several scenes
    /// (stems), the one of the frame's scene (`dam_0007` -> `dam`).
    /// @throw MeshError naming the obstacle mesh expected (`DIR/dam_obstacles_0007.ply`) when
    ///        there is none; SequenceError naming the frame when its name has no frame number.
    std::string pathFor(const FrameFile& frame) const;

private:
    struct Scene {
        std::string still;                    ///< <stem>_obstacles.<ext>, if any
        std::map<long, std::string> numbered; ///< frame number -> file
        size_t digits = 4;              ///< width of the numbers, for the names of missing ones
        std::string extension = ".ply"; ///< of the numbered files, for the same
    };
    std::string expectedPath(const std::string& stem, const Scene* scene, long number) const;

    std::string mSingle;                  ///< the one file given
    std::string mFolder;                  ///< where missing numbered meshes are expected
    std::map<std::string, Scene> mScenes; ///< by the scene stem before "_obstacles"
};

/// Loads an obstacle mesh (loadMesh()); unlike a fluid frame it must hold triangles.
/// @throw MeshError naming the file when it is missing, unreadable or has no triangles.
Mesh loadObstacleMesh(const std::string& path);

} // namespace render
} // namespace sph
