#include "Whitewater.h"

#include "Errors.h"

#include <geometry/Errors.h>
#include <geometry/PlyReader.h>

#include <filesystem>

namespace sph {
namespace render {

std::vector<std::string> whitewaterPaths(const std::string& folder,
                                         const std::vector<FrameFile>& frames) {
    std::error_code ec;
    if (!std::filesystem::is_directory(folder, ec))
        throw SequenceError(folder, "--whitewater: not a folder");
    std::vector<std::string> paths;
    for (const FrameFile& frame : frames) {
        paths.push_back((std::filesystem::path(folder) / (frame.stem + ".ply")).string());
        if (!std::filesystem::exists(paths.back(), ec))
            throw MeshError(paths.back(), "no whitewater point cloud for " + frame.path +
                                              " (sph_whitewater writes one a frame)");
    }
    return paths;
}

WhitewaterCloud loadWhitewater(const std::string& path) {
    try {
        geometry::PointCloud cloud = geometry::readPlyPoints(path);
        WhitewaterCloud out;
        out.positions.reserve(3 * cloud.positions.size());
        for (const auto& p : cloud.positions)
            out.positions.insert(out.positions.end(), {p.x(), p.y(), p.z()});
        out.kinds = std::move(cloud.kinds);
        return out;
    } catch (const geometry::MeshFileError& e) {
        throw MeshError(e.file(), e.problem());
    }
}

float whitewaterRadius(float option, const Bounds& scene) {
    return option > 0.0f ? option : 0.006f * (scene.empty() ? 1.0f : scene.radius());
}

} // namespace render
} // namespace sph
