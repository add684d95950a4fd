#include "ObstacleOutput.h"

#include "surfacing/MeshIO.h"

#include <geometry/Solid.h>
#include <geometry/TriangleMesh.h>

#include <filesystem>

namespace sph::tools {

ObstacleOutput::ObstacleOutput(const Scene& scene, float voxelSize)
    : mObstacles(scene.obstacles), mVoxelSize(voxelSize), mEdge(scene.particleSpacing) {
    for (const Shape& o : mObstacles)
        mMoves = mMoves || o.motion.moves();
}

std::vector<geometry::SolidPtr> ObstacleOutput::placed(double time) const {
    std::vector<geometry::SolidPtr> out;
    for (const Shape& o : mObstacles)
        out.push_back(solidAt(o, time));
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
    writeMesh(placed(0.0), path);
}

std::shared_ptr<const volume::CollisionGrid>
ObstacleOutput::atFrame(int frame, double time, const RunFolder& folder, bool grid) {
    if (empty())
        return nullptr;
    if (!mMoves) {
        if (!grid)
            return nullptr;
        if (!mStill)
            mStill = std::make_shared<const volume::CollisionGrid>(placed(0.0), mVoxelSize);
        return mStill;
    }
    const std::vector<geometry::SolidPtr> solids = placed(time);
    writeMesh(solids, folder.obstaclesPath(frame));
    if (!grid)
        return nullptr;
    return std::make_shared<const volume::CollisionGrid>(solids, mVoxelSize);
}

} // namespace sph::tools
