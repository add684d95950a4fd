// Our marching cubes (mc) against openvdb::tools::volumeToMesh (vdb, adaptivity 0) on the same
// analytic fog grids, in one run; prints the vdb/mc time ratio per grid at the end.
//
//   solid  a solid fog sphere like a solver frame: the whole inside active
//   band   only a 5-voxel shell around the surface active (a narrow band, like a level set's);
//          its inner edge makes a second surface, meshed by both meshers alike
//
// Sizes are targets of active voxels (the real counts are reported as counters), each with
// 1 and 2 TBB threads.
//   build-<dir>/bench/surfacing/bench_surfacing [--benchmark_filter=solid]
#include <surfacing/AnalyticGrids.h>
#include <surfacing/Surfacer.h>

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <string>
#include <utility>

namespace surf = sph::surfacing;

namespace {

constexpr double kVoxel = 0.01;
constexpr double kRamp = 2.0; // voxels
constexpr double kBand = 3.0; // voxels

openvdb::FloatGrid::Ptr grid(const std::string& shape, double targetVoxels)
{
    static std::map<std::pair<std::string, double>, openvdb::FloatGrid::Ptr> cache;
    static std::mutex mutex;
    std::lock_guard<std::mutex> lock(mutex);
    auto& g = cache[{shape, targetVoxels}];
    if (g) return g;
    surf::analytic::FogSettings fs;
    fs.voxelSize = kVoxel;
    fs.rampHalfWidth = kRamp;
    double radius; // voxels
    if (shape == "solid") {
        // Active where d < ramp: a ball of radius R + ramp.
        radius = std::cbrt(3.0 * targetVoxels / (4.0 * M_PI)) - kRamp;
    } else {
        // Active where -band < d < ramp: a shell (band + ramp) thick.
        fs.bandHalfWidth = kBand;
        radius = std::sqrt(targetVoxels / (4.0 * M_PI * (kBand + kRamp)));
    }
    g = surf::analytic::makeFogSphere(openvdb::Vec3d(0.00123, -0.00217, 0.00311), radius * kVoxel,
                                      fs);
    return g;
}

void run(benchmark::State& state, surf::Mesher mesher, const std::string& shape)
{
    const auto g = grid(shape, double(state.range(0)));
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism,
                                std::size_t(state.range(1)));
    std::size_t triangles = 0;
    for (auto _ : state) {
        const surf::TriangleMesh m = surf::meshGrid(*g, mesher, 0.5f, 0.0);
        triangles = m.triangles.size();
        benchmark::DoNotOptimize(m.points.data());
    }
    state.counters["activeVoxels"] = double(g->tree().activeVoxelCount());
    state.counters["triangles"] = double(triangles);
    state.counters["voxelsPerSecond"] = benchmark::Counter(
        double(g->tree().activeVoxelCount()) * double(state.iterations()),
        benchmark::Counter::kIsRate);
}

/// Collects real times to print the ratio table after the normal console output.
class RatioReporter : public benchmark::ConsoleReporter {
public:
    void ReportRuns(const std::vector<Run>& runs) override
    {
        for (const Run& r : runs) {
            if (r.run_type == Run::RT_Iteration && r.error_occurred == false) {
                mTimes[r.benchmark_name()] = r.GetAdjustedRealTime();
            }
        }
        ConsoleReporter::ReportRuns(runs);
    }
    void printRatios() const
    {
        std::printf("\n%-44s %10s %10s %8s\n", "grid", "mc ms", "vdb ms", "vdb/mc");
        for (const auto& [name, mc] : mTimes) {
            if (name.rfind("mc/", 0) != 0) continue;
            const auto vdb = mTimes.find("vdb/" + name.substr(3));
            if (vdb == mTimes.end()) continue;
            std::printf("%-44s %10.1f %10.1f %8.2f\n", name.substr(3).c_str(), mc, vdb->second,
                        vdb->second / mc);
        }
    }

private:
    std::map<std::string, double> mTimes;
};

} // namespace

int main(int argc, char** argv)
{
    openvdb::initialize();
    for (const char* shape : {"solid", "band"}) {
        for (const auto& [name, mesher] :
             {std::pair{"mc", surf::Mesher::MarchingCubes}, std::pair{"vdb", surf::Mesher::Vdb}}) {
            benchmark::RegisterBenchmark((std::string(name) + "/" + shape).c_str(),
                                         [mesher = mesher, shape = std::string(shape)](
                                             benchmark::State& s) { run(s, mesher, shape); })
                ->ArgsProduct({{100000, 754000, 3000000}, {1, 2}})
                ->ArgNames({"voxels", "threads"})
                ->Unit(benchmark::kMillisecond)
                ->UseRealTime()
                ->MinTime(1.0);
        }
    }
    benchmark::Initialize(&argc, argv);
    RatioReporter reporter;
    benchmark::RunSpecifiedBenchmarks(&reporter);
    reporter.printRatios();
    benchmark::Shutdown();
    return 0;
}
