// libFuzzer target: a frame file read and meshed as sph_surface does it (readFloatGrid of the
// "density" grid, then our marching cubes at the default iso value). The only errors allowed
// are FrameReadError (the file) and SettingsError (the grid does not suit the mesher); any
// other exception, a crash, a hang or a sanitizer report is a finding. The mesh must index
// only its own vertices and have one finite point and normal per vertex.
#include "FuzzChunkGuard.h"
#include "FuzzSupport.h"

#include <surfacing/Errors.h>
#include <surfacing/MarchingCubes.h>
#include <surfacing/Surfacer.h>
#include <surfacing/VdbIO.h>

#include <cmath>
#include <cstdint>
#include <exception>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    namespace surf = sph::surfacing;
    using sph::fuzz::finding;
    const std::string& inputPath = sph::fuzz::writeInput(data, size, "fuzz_vdb");
    try {
        const openvdb::FloatGrid::Ptr grid = surf::readFloatGrid(inputPath, "density");
        const float iso = surf::defaultIsoValue(*grid);
        const surf::TriangleMesh mesh = surf::marchingCubes(*grid, surf::settingsFor(*grid, iso));
        if (mesh.normals.size() != mesh.points.size())
            finding("mesh with " + std::to_string(mesh.points.size()) + " points but " +
                    std::to_string(mesh.normals.size()) + " normals");
        for (std::size_t i = 0; i < mesh.points.size(); ++i) {
            for (int a = 0; a < 3; ++a) {
                if (!std::isfinite(mesh.points[i][a]) || !std::isfinite(mesh.normals[i][a]))
                    finding("vertex " + std::to_string(i) + " is not finite");
            }
        }
        for (const surf::Triangle& t : mesh.triangles) {
            for (std::uint32_t v : t) {
                if (v >= mesh.points.size())
                    finding("triangle index " + std::to_string(v) + " of " +
                            std::to_string(mesh.points.size()) + " points");
            }
        }
    } catch (const surf::FrameReadError& e) {
        if (e.file() != inputPath)
            finding(std::string("FrameReadError not naming the file: ") + e.what());
    } catch (const surf::SettingsError&) {
    } catch (const std::exception& e) {
        finding(std::string("not a FrameReadError: ") + e.what());
    }
    return 0;
}
