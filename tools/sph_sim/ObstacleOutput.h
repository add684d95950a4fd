#pragma once
/// @file ObstacleOutput.h
/// The obstacles leave the solver: their surface as a mesh beside the frames (one file when
/// none moves, one a frame when any does; RunFolder names them) and as the `collision` level
/// set in every frame file, both made from the same solids the solver uses, where their
/// motion has them at the frame's time.

#include "RunFolder.h"

#include "solver/Scene.h"
#include "volume/FrameWriter.h"

#include <memory>
#include <vector>

namespace sph::tools {

class ObstacleOutput {
public:
    /// For the obstacles of @a scene, the level set on voxels of @a voxelSize.
    ObstacleOutput(const Scene& scene, float voxelSize);

    bool empty() const { return mObstacles.empty(); }
    bool moves() const { return mMoves; }

    /// When no obstacle moves: writes <stem>_obstacles.ply unless it is there already
    /// (@a rewrite: write it anyway). Nothing without obstacles or when one moves.
    /// @throw surfacing::MeshWriteError naming the file.
    void writeStill(const RunFolder& folder, bool rewrite) const;

    /// The `collision` grid of frame @a frame at time @a time (the obstacles where solidAt()
    /// has them, as the solver does): made once when none moves, else each call, which also
    /// writes that frame's <stem>_obstacles_NNNN.ply. Null without obstacles or without
    /// @a grid (the mesh is written all the same).
    /// @throw surfacing::MeshWriteError naming the file.
    std::shared_ptr<const volume::CollisionGrid> atFrame(int frame, double time,
                                                         const RunFolder& folder, bool grid = true);

private:
    std::vector<geometry::SolidPtr> placed(double time) const;
    void writeMesh(const std::vector<geometry::SolidPtr>& solids, const std::string& path) const;

    std::vector<Shape> mObstacles;
    bool mMoves = false;
    float mVoxelSize, mEdge;
    std::shared_ptr<const volume::CollisionGrid> mStill;
};

} // namespace sph::tools
