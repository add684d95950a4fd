// Writes the analytic test shapes as frame files, for `sph_surface --compare` runs in
// docs/surfacing.md:
//   make_analytic_frames DIR [VOXEL_SIZE]
// -> DIR/sphere_0001.vdb (radius 1), DIR/torus_0002.vdb (0.8 / 0.3),
//    DIR/twospheres_0003.vdb (two radius-0.6 spheres touching); grid `density`, fog volume.
#include <surfacing/AnalyticGrids.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>

namespace analytic = sph::surfacing::analytic;

int main(int argc, char** argv) {
    if (argc < 2 || argc > 3) {
        std::fprintf(stderr, "usage: %s DIR [VOXEL_SIZE (default 0.05)]\n", argv[0]);
        return 1;
    }
    try {
        openvdb::initialize();
        const std::filesystem::path dir(argv[1]);
        std::filesystem::create_directories(dir);
        analytic::FogSettings fs;
        fs.voxelSize = argc == 3 ? std::stod(argv[2]) : 0.05;
        const openvdb::Vec3d c(0.0123, -0.0217, 0.0311);
        const std::pair<std::string, openvdb::FloatGrid::Ptr> frames[] = {
            {"sphere_0001.vdb", analytic::makeFogSphere(c, 1.0, fs)},
            {"torus_0002.vdb", analytic::makeFogTorus(c, 0.8, 0.3, fs)},
            {"twospheres_0003.vdb", analytic::makeFogTwoSpheres(c, 0.6, fs)}};
        for (const auto& [name, grid] : frames) {
            openvdb::io::File((dir / name).string()).write({grid});
            std::printf("%s: %llu active voxels\n", (dir / name).c_str(),
                        static_cast<unsigned long long>(grid->tree().activeVoxelCount()));
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "make_analytic_frames: %s\n", e.what());
        return 1;
    }
    return 0;
}
