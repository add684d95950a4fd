#include "ObstacleOutput.h"

#include "surfacing/MeshIO.h"

#include <geometry/PosedSolid.h>
#include <geometry/TriangleMesh.h>

#include <filesystem>

namespace sph::tools {

ObstacleOutput::ObstacleOutput(const Scene& scene, float voxelSize)
    : mVoxelSize(voxelSize), mEdge(scene.particleSpacing) {
    for (const Shape& o : scene.obstacles) {
        mBodies.push_back(solidOf(o));
        mMoving.push_back(o.motion.moves());
        mMoves = mMoves || o.motion.moves();
    }
}

std::vector<geometry::SolidPtr>
ObstacleOutput::placed(const std::vector<geometry::Pose>& poses) const {
    std::vector<geometry::SolidPtr> out;
    for (std::size_t o = 0; o < mBodies.size(); ++o)
        out.push_back(mMoving[o] && o < poses.size()
                          ? std::make_shared<geometry::PosedSolid>(mBodies[o], poses[o])
                          : mBodies[o]);
    return out;
}

void ObstacleOutput::writeMesh(const std::vector<geometry::SolidPtr>& solids,
                               const std::string& path) const {
    surfacing::TriangleMesh out;
    for (const geometry::SolidPtr& s : solids) {
        const geometry::TriangleMesh m = geometry::withCreaseNormals(s->surfaceMesh(mEdge));
        const auto base = static_cast<std::uint32_t>(out.points.size());
        for (std::size_t v = 0; v < m.vertices.size(); ++v) {
            out.points.push_back({m.vertices[v][0], m.vertices[v][1], m.vertices[v][2]});
            out.normals.push_back({m.normals[v][0], m.normals[v][1], m.normals[v][2]});
        }
        for (const geometry::Triangle& t : m.triangles)
            out.triangles.push_back({base + t[0], base + t[1], base + t[2]});
    }
    surfacing::writeMesh(out, path, surfacing::MeshFormat::Ply);
}

void ObstacleOutput::writeStill(const RunFolder& folder, bool rewrite) const {
    if (empty() || mMoves)
        return;
    const std::string path = folder.obstaclesPath();
    if (!rewrite && std::filesystem::exists(path))
        return;
    writeMesh(mBodies, path);
}

std::shared_ptr<const volume::CollisionGrid>
ObstacleOutput::atFrame(int frame, const std::vector<geometry::Pose>& poses,
                        const RunFolder& folder, bool grid) {
    if (empty())
        return nullptr;
    if (!mMoves) {
        if (!grid)
            return nullptr;
        if (!mStill)
            mStill = std::make_shared<const volume::CollisionGrid>(mBodies, mVoxelSize);
        return mStill;
    }
    const std::vector<geometry::SolidPtr> solids = placed(poses);
    writeMesh(solids, folder.obstaclesPath(frame));
    if (!grid)
        return nullptr;
    return std::make_shared<const volume::CollisionGrid>(solids, mVoxelSize);
}

} // namespace sph::tools
