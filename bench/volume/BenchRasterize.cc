/// @file BenchRasterize.cc
/// Times sph::volume::rasterize against openvdb::tools::ParticlesToLevelSet on the same
/// particles and voxel size, and prints the ratio. A plain timing program (one run of a few
/// seconds per case is the measurement; Google Benchmark's repetitions would take minutes).
///
///   bench_rasterize                 the three standard cases (10k, 100k, 1M particles)
///   bench_rasterize --case small    only 10k and 100k
///   bench_rasterize N d r voxel h   one custom case: N particles of spacing d, PTLS radius r,
///                                   voxel size, SPH support radius h (all m)
///   bench_rasterize --frame DIR     writeFrame of the 100k case into DIR, per option set
///   bench_rasterize --surface       the `surface` level set of the 100k case by the crossings,
///                                   fast sweeping and levelSetRebuild, and how far apart
///                                   their distances are
///   bench_rasterize --surface-of F  the same for the `density` grid of frame file F
/// Options: --reps K (best of K runs; default 3, and 1 for cases of 500k particles or more),
/// --no-ptls, --density-only (skip density + vel), --anisotropic (also the anisotropic
/// density, output.surfaceKernel, alternating with the isotropic one rep by rep). Each case prints
/// the load average (the machine may be shared) before it runs. --kernels: also the density
/// with the cubic spline and Wendland C2 (RasterSettings::densityKernel, the run's
/// kernel.type), alternating with poly6 rep by rep.

#include "volume/FrameWriter.h"
#include "volume/Rasterize.h"
#include "volume/Surface.h"

#include <openvdb/tools/ParticlesToLevelSet.h>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

struct Case {
    std::size_t count;
    float spacing, radius, voxel, support;
};

/// A dam-break-like column n x 2n x n on a lattice of spacing d, jittered by +-0.1 d
/// (deterministically), with a velocity field.
struct Block {
    std::vector<float> pos, vel;
    std::size_t count() const { return pos.size() / 3; }
};

Block makeBlock(std::size_t target, float d) {
    const int n = std::max(1, int(std::lround(std::cbrt(double(target) / 2.0))));
    Block b;
    unsigned state = 12345u;
    auto jitter = [&state, d] {
        state = state * 1664525u + 1013904223u;
        return (float(state >> 8) / float(1u << 24) - 0.5f) * 0.2f * d;
    };
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < 2 * n; ++j)
            for (int k = 0; k < n; ++k) {
                const float x = i * d + jitter(), y = j * d + jitter(), z = k * d + jitter();
                b.pos.insert(b.pos.end(), {x, y, z});
                b.vel.insert(b.vel.end(), {0.1f * y, -1.0f, 0.2f * x});
            }
    return b;
}

/// The ParticleList concept of ParticlesToLevelSet over our arrays.
class PtlsParticles {
public:
    using PosType = openvdb::Vec3R;
    PtlsParticles(const Block& b, float radius) : mBlock(b), mRadius(radius) {}
    size_t size() const { return mBlock.count(); }
    void getPos(size_t i, openvdb::Vec3R& p) const {
        p = openvdb::Vec3R(mBlock.pos[3 * i], mBlock.pos[3 * i + 1], mBlock.pos[3 * i + 2]);
    }
    void getPosRad(size_t i, openvdb::Vec3R& p, openvdb::Real& r) const {
        getPos(i, p);
        r = mRadius;
    }

private:
    const Block& mBlock;
    double mRadius;
};

/// Wall and process CPU time of the fastest of `reps` runs. CPU time is the steadier
/// measure on a shared machine (other jobs stretch wall time, not CPU time).
struct Timing {
    double wall = 1e300, cpu = 1e300;
};

double cpuNow() {
    timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

Timing measure(const std::function<void()>& f, int reps) {
    Timing best;
    for (int r = 0; r < reps; ++r) {
        const double c0 = cpuNow();
        const auto t0 = std::chrono::steady_clock::now();
        f();
        const auto t1 = std::chrono::steady_clock::now();
        const double c1 = cpuNow();
        best.wall = std::min(best.wall, std::chrono::duration<double>(t1 - t0).count());
        best.cpu = std::min(best.cpu, c1 - c0);
    }
    return best;
}

/// --density-only: skip the density + vel timing (for profiling).
bool gDensityOnly = false;
/// --anisotropic: time the anisotropic density too, alternating with the isotropic one.
bool gAnisotropic = false;
bool gKernels = false;

/// The 1-minute load average, or -1 if /proc/loadavg cannot be read.
double loadAverage() {
    double load = -1.0;
    if (std::FILE* f = std::fopen("/proc/loadavg", "r")) {
        if (std::fscanf(f, "%lf", &load) != 1)
            load = -1.0;
        std::fclose(f);
    }
    return load;
}

/// reps <= 0: the default (3, or 1 for the 1M case).
void run(const Case& c, int reps, bool ptls) {
    const Block block = makeBlock(c.count, c.spacing);
    if (reps <= 0)
        reps = block.count() >= 500000 ? 1 : 3;
    std::printf("load average %.2f\n", loadAverage());
    sph::volume::ParticleView view;
    view.count = block.count();
    view.positions = block.pos.data();
    view.velocities = block.vel.data();
    sph::volume::RasterSettings s;
    s.voxelSize = c.voxel;
    s.supportRadius = c.support;
    s.particleSpacing = c.spacing;
    s.restDensity = 1000.0f;
    s.particleMass = 1000.0f * c.spacing * c.spacing * c.spacing;

    openvdb::Index64 densityVoxels = 0, ptlsVoxels = 0, anisoVoxels = 0;
    Timing tDensity, tAniso, tKernel[2];
    sph::volume::RasterSettings anisotropic = s;
    anisotropic.kernel = sph::volume::SurfaceKernel::Anisotropic;
    for (int r = 0; r < reps; ++r) {
        const Timing t = measure(
            [&] { densityVoxels = sph::volume::rasterizeDensity(view, s)->activeVoxelCount(); }, 1);
        tDensity.wall = std::min(tDensity.wall, t.wall);
        tDensity.cpu = std::min(tDensity.cpu, t.cpu);
        for (int k = 0; gKernels && k < 2; ++k) {
            sph::volume::RasterSettings other = s;
            other.densityKernel = k == 0 ? sph::volume::DensityKernel::CubicSpline
                                         : sph::volume::DensityKernel::WendlandC2;
            const Timing o = measure([&] { sph::volume::rasterizeDensity(view, other); }, 1);
            tKernel[k].wall = std::min(tKernel[k].wall, o.wall);
            tKernel[k].cpu = std::min(tKernel[k].cpu, o.cpu);
        }
        if (!gAnisotropic)
            continue;
        const Timing a = measure(
            [&] {
                anisoVoxels = sph::volume::rasterizeDensity(view, anisotropic)->activeVoxelCount();
            },
            1);
        tAniso.wall = std::min(tAniso.wall, a.wall);
        tAniso.cpu = std::min(tAniso.cpu, a.cpu);
    }
    Timing tBoth;
    if (!gDensityOnly)
        tBoth = measure([&] { sph::volume::rasterize(view, s); }, reps);
    std::printf("%8zu particles d %.3f voxel %.4f h %.3f (%llu voxels):\n"
                "    density      wall %7.3f s  cpu %7.3f s\n",
                view.count, c.spacing, c.voxel, c.support, (unsigned long long)densityVoxels,
                tDensity.wall, tDensity.cpu);
    for (int k = 0; gKernels && k < 2; ++k)
        std::printf("    density, %s  wall %7.3f s  cpu %7.3f s (%.2fx poly6's wall)\n",
                    k == 0 ? "cubicSpline" : "wendlandC2", tKernel[k].wall, tKernel[k].cpu,
                    tKernel[k].wall / tDensity.wall);
    if (!gDensityOnly)
        std::printf("    density+vel  wall %7.3f s  cpu %7.3f s\n", tBoth.wall, tBoth.cpu);
    if (gAnisotropic)
        std::printf("    anisotropic density  wall %7.3f s  cpu %7.3f s (%llu voxels)\n"
                    "    anisotropic / isotropic density: wall %.2fx cpu %.2fx\n",
                    tAniso.wall, tAniso.cpu, (unsigned long long)anisoVoxels,
                    tAniso.wall / tDensity.wall, tAniso.cpu / tDensity.cpu);
    if (ptls) {
        const Timing tPtls = measure(
            [&] {
                auto ls = openvdb::createLevelSet<openvdb::FloatGrid>(c.voxel, 3.0);
                openvdb::tools::ParticlesToLevelSet<openvdb::FloatGrid> raster(*ls);
                raster.rasterizeSpheres(PtlsParticles(block, c.radius));
                raster.finalize();
                ptlsVoxels = ls->activeVoxelCount();
            },
            reps);
        std::printf("    PTLS r %.3f  wall %7.3f s  cpu %7.3f s (%llu voxels)\n"
                    "    PTLS / density: wall %.1fx cpu %.1fx\n",
                    c.radius, tPtls.wall, tPtls.cpu, (unsigned long long)ptlsVoxels,
                    tPtls.wall / tDensity.wall, tPtls.cpu / tDensity.cpu);
        if (!gDensityOnly)
            std::printf("    PTLS / density+vel: wall %.1fx cpu %.1fx\n", tPtls.wall / tBoth.wall,
                        tPtls.cpu / tBoth.cpu);
    }
    std::fflush(stdout);
}

/// Times writeFrame (rasterise + surface + points + Blosc + atomic write) on 100k particles.
void runFrames(const std::string& dir, int reps) {
    const Block block = makeBlock(100000, 0.02f);
    sph::volume::ParticleView view;
    view.count = block.count();
    view.positions = block.pos.data();
    view.velocities = block.vel.data();
    sph::volume::RasterSettings s;
    s.voxelSize = 0.005f;
    s.supportRadius = 0.04f;
    s.particleSpacing = 0.02f;
    s.particleMass = 1000.0f * 0.02f * 0.02f * 0.02f;
    sph::volume::FrameMetadata meta;
    struct Variant {
        const char* name;
        sph::volume::WriteOptions options;
    };
    std::vector<Variant> variants(4);
    const std::string points = dir + "/bench_points.vdb";
    variants[0].name = "density, vel, surface, points (own file)";
    variants[0].options.pointsPath = points;
    variants[1].name = "density + vel only";
    variants[1].options.surface = false;
    variants[2].name = "density + vel + surface";
    variants[3].name = "density, vel, surface, points, half floats";
    variants[3].options.half = true;
    variants[3].options.pointsPath = points;
    std::printf("writeFrame, %zu particles, voxel 0.005, h 0.04:\n", view.count);
    for (const Variant& v : variants) {
        sph::volume::FrameSummary summary;
        const Timing t = measure(
            [&] {
                summary =
                    sph::volume::writeFrame(dir + "/bench_frame.vdb", view, s, meta, v.options);
            },
            reps);
        std::printf("    %-42s wall %7.3f s  cpu %7.3f s  %7.1f MB\n", v.name, t.wall, t.cpu,
                    double(summary.fileBytes + summary.pointsFileBytes) / 1e6);
    }
    std::remove((dir + "/bench_frame.vdb").c_str());
    std::remove(points.c_str());
}

/// Times surfaceFromDensity by the crossings, by fast sweeping and by levelSetRebuild on the
/// density of the 100k block at voxel d/2 (the solver's default) and d/4 (each method once a
/// round, the rounds alternating), and compares the first two with the rebuild on the voxels
/// active in both.
/// Times the three methods on @a density (each once a round, the rounds alternating) and
/// compares the first two with levelSetRebuild on the voxels active in both.
void timeSurfaces(const openvdb::FloatGrid& density, const char* what, int reps) {
    using sph::volume::SurfaceMethod;
    const SurfaceMethod methods[3] = {SurfaceMethod::Crossings, SurfaceMethod::FastSweeping,
                                      SurfaceMethod::MeshRebuild};
    const char* names[3] = {"crossings", "fast sweeping", "levelSetRebuild"};
    const double voxel = density.voxelSize()[0];
    openvdb::FloatGrid::Ptr out[3];
    Timing best[3];
    const double load = loadAverage();
    for (int round = 0; round < std::max(1, reps); ++round)
        for (int m = 0; m < 3; ++m) {
            const Timing t = measure(
                [&] { out[m] = sph::volume::surfaceFromDensity(density, 0.5f, 3.0f, methods[m]); },
                1);
            if (round == 0 || t.wall < best[m].wall)
                best[m] = t;
        }
    std::printf("surface of %s, voxel %.4f (%llu density voxels), half width 3, best of %d "
                "alternating rounds, load %.2f before:\n",
                what, voxel, (unsigned long long)density.activeVoxelCount(), std::max(1, reps),
                load);
    const auto& other = out[2]->tree();
    for (int m = 0; m < 3; ++m) {
        double sum = 0.0, worst = 0.0;
        std::size_t both = 0;
        for (auto it = out[m]->cbeginValueOn(); it; ++it) {
            if (!other.isValueOn(it.getCoord()))
                continue;
            const double e = std::abs(double(*it) - double(other.getValue(it.getCoord()))) / voxel;
            sum += e;
            worst = std::max(worst, e);
            ++both;
        }
        std::printf("    %-16s wall %7.3f s  cpu %7.3f s  (%llu voxels)", names[m], best[m].wall,
                    best[m].cpu, (unsigned long long)out[m]->activeVoxelCount());
        if (m < 2)
            std::printf("  vs levelSetRebuild on %zu voxels: mean %.3f, max %.3f voxels; "
                        "rebuild / this: wall %.1fx cpu %.1fx",
                        both, both ? sum / double(both) : 0.0, worst, best[2].wall / best[m].wall,
                        best[2].cpu / best[m].cpu);
        std::printf("\n");
    }
    std::fflush(stdout);
}

/// timeSurfaces on the density of the 100k block at voxel d/2 (the solver's default) and d/4.
void runSurface(int reps) {
    const Block block = makeBlock(100000, 0.02f);
    sph::volume::ParticleView view;
    view.count = block.count();
    view.positions = block.pos.data();
    for (float voxel : {0.01f, 0.005f}) {
        sph::volume::RasterSettings s;
        s.voxelSize = voxel;
        s.supportRadius = 0.04f;
        s.particleSpacing = 0.02f;
        s.particleMass = 1000.0f * 0.02f * 0.02f * 0.02f;
        const openvdb::FloatGrid::Ptr density = sph::volume::rasterizeDensity(view, s);
        const std::string what = std::to_string(view.count) + " particles";
        timeSurfaces(*density, what.c_str(), reps);
    }
}

/// timeSurfaces on the `density` grid of a frame file.
void runSurfaceOf(const std::string& path, int reps) {
    openvdb::io::File file(path);
    file.open();
    const openvdb::FloatGrid::Ptr density =
        openvdb::gridPtrCast<openvdb::FloatGrid>(file.readGrid("density"));
    file.close();
    if (!density)
        throw std::runtime_error(path + ": no float grid named density");
    timeSurfaces(*density, path.c_str(), reps);
}

} // namespace

int main(int argc, char** argv) {
    int reps = 0;
    bool ptls = true, smallOnly = false, surface = false;
    std::string frameDir, surfaceOf;
    std::vector<double> numbers;
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--reps") && i + 1 < argc)
            reps = std::atoi(argv[++i]);
        else if (!std::strcmp(argv[i], "--density-only"))
            gDensityOnly = true;
        else if (!std::strcmp(argv[i], "--surface"))
            surface = true;
        else if (!std::strcmp(argv[i], "--surface-of") && i + 1 < argc)
            surfaceOf = argv[++i];
        else if (!std::strcmp(argv[i], "--anisotropic"))
            gAnisotropic = true;
        else if (!std::strcmp(argv[i], "--kernels"))
            gKernels = true;
        else if (!std::strcmp(argv[i], "--no-ptls"))
            ptls = false;
        else if (!std::strcmp(argv[i], "--frame") && i + 1 < argc)
            frameDir = argv[++i];
        else if (!std::strcmp(argv[i], "--case") && i + 1 < argc) {
            smallOnly = !std::strcmp(argv[++i], "small");
        } else
            numbers.push_back(std::atof(argv[i]));
    }
    sph::volume::initializeOpenVdb();
    std::printf("threads: %d, OpenVDB %s\n", tbb::info::default_concurrency(),
                openvdb::getLibraryVersionString());
    if (!frameDir.empty()) {
        runFrames(frameDir, reps > 0 ? reps : 3);
        return 0;
    }
    if (surface) {
        runSurface(reps > 0 ? reps : 3);
        return 0;
    }
    if (!surfaceOf.empty()) {
        runSurfaceOf(surfaceOf, reps > 0 ? reps : 3);
        return 0;
    }
    if (numbers.size() == 5) {
        run({std::size_t(numbers[0]), float(numbers[1]), float(numbers[2]), float(numbers[3]),
             float(numbers[4])},
            reps, ptls);
        return 0;
    }
    if (!numbers.empty()) {
        std::fprintf(stderr, "bench_rasterize: expected N d r voxel h, got %zu numbers\n",
                     numbers.size());
        return 1;
    }
    // spacing d, PTLS radius r = d / 2, SPH support h = 2 d (the solver's defaults).
    run({10000, 0.02f, 0.01f, 0.005f, 0.04f}, reps, ptls);
    run({100000, 0.02f, 0.01f, 0.005f, 0.04f}, reps, ptls);
    if (smallOnly)
        return 0;
    // The reference: 1M particles of radius 0.02 at voxel 0.005.
    run({1000000, 0.02f, 0.02f, 0.005f, 0.04f}, reps, ptls);
    return 0;
}
