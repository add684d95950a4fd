// Our marching cubes (mc) against openvdb::tools::volumeToMesh (vdb, adaptivity 0) on the same
// analytic fog grids, in one run; prints the vdb/mc time ratio per grid at the end.
//
//   solid  a solid fog sphere like a solver frame: the whole inside active
//   band   only a 5-voxel shell around the surface active (a narrow band, like a level set's);
//          its inner edge makes a second surface, meshed by both meshers alike
//
// Sizes are targets of active voxels (the real counts are reported as counters), each with
// 1 and 2 TBB threads.
//   build-<dir>/bench/surfacing/bench_surfacing [--benchmark_filter=solid] [FRAME.vdb ...]
// Frame files given after the flags are benchmarked too (their `density` grid).
#include <surfacing/AnalyticGrids.h>
#include <surfacing/Surfacer.h>
#include <surfacing/VdbIO.h>

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <string>
#include <utility>

namespace surf = sph::surfacing;

namespace {

constexpr double kVoxel = 0.01;
constexpr double kRamp = 2.0; // voxels
constexpr double kBand = 3.0; // voxels

openvdb::FloatGrid::Ptr grid(const std::string& shape, double targetVoxels) {
    static std::map<std::pair<std::string, double>, openvdb::FloatGrid::Ptr> cache;
    static std::mutex mutex;
    std::lock_guard<std::mutex> lock(mutex);
    auto& g = cache[{shape, targetVoxels}];
    if (g)
        return g;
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

/// With --benchmark_repetitions: the fastest repetition, the best estimate of the work on a
/// machine shared with other jobs (they only ever add time).
double minimum(const std::vector<double>& v) {
    return *std::min_element(v.begin(), v.end());
}

std::vector<openvdb::FloatGrid::Ptr>& frames() {
    static std::vector<openvdb::FloatGrid::Ptr> list;
    return list;
}

void run(benchmark::State& state, surf::Mesher mesher, const std::string& shape) {
    const auto g = shape == "frame" ? frames()[std::size_t(state.range(0))]
                                    : grid(shape, double(state.range(0)));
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
    state.counters["voxelsPerSecond"] =
        benchmark::Counter(double(g->tree().activeVoxelCount()) * double(state.iterations()),
                           benchmark::Counter::kIsRate);
}

/// Collects times (the minimum when --benchmark_repetitions is given) to print the vdb/mc
/// ratios after the normal console output: wall-clock, and CPU time of the calling thread
/// (equal to the work with threads:1, and steadier than wall-clock on a shared machine).
class RatioReporter : public benchmark::ConsoleReporter {
public:
    void ReportRuns(const std::vector<Run>& runs) override {
        for (const Run& r : runs) {
            if (r.error_occurred)
                continue;
            const bool best = r.run_type == Run::RT_Aggregate && r.aggregate_name == "min";
            if (r.run_type == Run::RT_Iteration || best) {
                Times& t = mTimes[r.run_name.str()];
                if (best || !t.best)
                    t = {r.GetAdjustedRealTime(), r.GetAdjustedCPUTime(), best};
            }
        }
        ConsoleReporter::ReportRuns(runs);
    }
    void printRatios() const {
        std::printf("\n%-34s %9s %9s %7s | %9s %9s %7s\n", "grid", "mc wall", "vdb wall", "vdb/mc",
                    "mc cpu", "vdb cpu", "vdb/mc");
        for (const auto& [name, mc] : mTimes) {
            if (name.rfind("mc/", 0) != 0)
                continue;
            const auto vdb = mTimes.find("vdb/" + name.substr(3));
            if (vdb == mTimes.end())
                continue;
            std::string label = name.substr(3);
            label = label.substr(0, label.find("/min_time"));
            std::printf("%-34s %9.1f %9.1f %7.2f | %9.1f %9.1f %7.2f\n", label.c_str(), mc.real,
                        vdb->second.real, vdb->second.real / mc.real, mc.cpu, vdb->second.cpu,
                        vdb->second.cpu / mc.cpu);
        }
        std::printf("(milliseconds; ratio > 1: our marching cubes is faster)\n");
    }

private:
    struct Times {
        double real = 0.0, cpu = 0.0;
        bool best = false;
    };
    std::map<std::string, Times> mTimes;
};

} // namespace

int main(int argc, char** argv) {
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
                ->MinTime(0.5)
                ->ComputeStatistics("min", minimum);
        }
    }
    benchmark::Initialize(&argc, argv);
    // Arguments left after Google Benchmark's own flags: solver frame files (grid `density`).
    for (int i = 1; i < argc; ++i) {
        frames().push_back(surf::readFloatGrid(argv[i], "density"));
        const std::string stem = std::filesystem::path(argv[i]).stem().string();
        for (const auto& [name, mesher] :
             {std::pair{"mc", surf::Mesher::MarchingCubes}, std::pair{"vdb", surf::Mesher::Vdb}}) {
            benchmark::RegisterBenchmark(
                (std::string(name) + "/frame:" + stem).c_str(),
                [mesher = mesher](benchmark::State& s) { run(s, mesher, "frame"); })
                ->ArgsProduct({{long(frames().size() - 1)}, {1, 2}})
                ->ArgNames({"index", "threads"})
                ->Unit(benchmark::kMillisecond)
                ->UseRealTime()
                ->MinTime(0.5)
                ->ComputeStatistics("min", minimum);
        }
    }
    RatioReporter reporter;
    benchmark::RunSpecifiedBenchmarks(&reporter);
    reporter.printRatios();
    benchmark::Shutdown();
    return 0;
}
