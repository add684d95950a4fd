// Paired timing of our marching cubes (mc) and volumeToMesh (vdb, adaptivity 0): on each grid
// the two meshers run alternately, so load from other jobs on a shared machine falls on both
// alike; prints the fastest and the median of the runs and the ratio of the fastest.
//   paired_timing [--runs N] [--threads T] [FRAME.vdb ...]
// Grids: solid fog spheres and 5-voxel sphere bands (as in bench_surfacing) of about 754k and
// 3.0M active voxels, then the `density` grid of each frame file given.
#include <surfacing/AnalyticGrids.h>
#include <surfacing/Surfacer.h>
#include <surfacing/VdbIO.h>

#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace surf = sph::surfacing;

namespace {

double seconds(const openvdb::FloatGrid& grid, surf::Mesher mesher, std::size_t& triangles) {
    const auto start = std::chrono::steady_clock::now();
    const surf::TriangleMesh mesh = surf::meshGrid(grid, mesher, 0.5f, 0.0);
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    triangles = mesh.triangles.size();
    return s;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

} // namespace

int main(int argc, char** argv) {
    try {
        openvdb::initialize();
        int runs = 15, threads = 0;
        std::vector<std::pair<std::string, openvdb::FloatGrid::Ptr>> grids;
        std::vector<std::string> files;
        for (int i = 1; i < argc; ++i) {
            const std::string a = argv[i];
            if (a == "--runs" && i + 1 < argc)
                runs = std::stoi(argv[++i]);
            else if (a == "--threads" && i + 1 < argc)
                threads = std::stoi(argv[++i]);
            else
                files.push_back(a);
        }
        std::unique_ptr<tbb::global_control> control;
        if (threads > 0) {
            control = std::make_unique<tbb::global_control>(
                tbb::global_control::max_allowed_parallelism, std::size_t(threads));
        }
        const double ramp = 2.0, band = 3.0, voxel = 0.01;
        for (double target : {754000.0, 3000000.0}) {
            surf::analytic::FogSettings fs;
            fs.voxelSize = voxel;
            fs.rampHalfWidth = ramp;
            const openvdb::Vec3d c(0.00123, -0.00217, 0.00311);
            const double rs = std::cbrt(3.0 * target / (4.0 * M_PI)) - ramp;
            grids.emplace_back("solid " + std::to_string(long(target)),
                               surf::analytic::makeFogSphere(c, rs * voxel, fs));
            fs.bandHalfWidth = band;
            const double rb = std::sqrt(target / (4.0 * M_PI * (band + ramp)));
            grids.emplace_back("band " + std::to_string(long(target)),
                               surf::analytic::makeFogSphere(c, rb * voxel, fs));
        }
        for (const std::string& f : files) {
            grids.emplace_back(std::filesystem::path(f).stem().string(),
                               surf::readFloatGrid(f, "density"));
        }

        std::printf("%d alternating runs each, %s threads\n", runs,
                    threads > 0 ? std::to_string(threads).c_str() : "all");
        std::printf("%-20s %9s %9s | %9s %9s | %9s %9s | %7s\n", "grid", "voxels", "triangles",
                    "mc min", "mc med", "vdb min", "vdb med", "vdb/mc");
        for (const auto& [name, grid] : grids) {
            std::vector<double> mc, vdb;
            std::size_t tris = 0, trisVdb = 0;
            for (int r = 0; r < runs; ++r) {
                mc.push_back(seconds(*grid, surf::Mesher::MarchingCubes, tris));
                vdb.push_back(seconds(*grid, surf::Mesher::Vdb, trisVdb));
            }
            const double mcMin = *std::min_element(mc.begin(), mc.end());
            const double vdbMin = *std::min_element(vdb.begin(), vdb.end());
            std::printf(
                "%-20s %9llu %9zu | %7.1f ms %6.1f ms | %6.1f ms %6.1f ms | %7.2f\n", name.c_str(),
                static_cast<unsigned long long>(grid->tree().activeVoxelCount()), tris, 1e3 * mcMin,
                1e3 * median(mc), 1e3 * vdbMin, 1e3 * median(vdb), vdbMin / mcMin);
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "paired_timing: %s\n", e.what());
        return 1;
    }
    return 0;
}
