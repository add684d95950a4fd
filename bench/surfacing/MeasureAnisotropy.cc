/// measure_anisotropy: the isotropic against the anisotropic surface kernel
/// (output.surfaceKernel) on the cases of docs/surfacing.md, "Anisotropic kernels":
///   pool   a pool simulated to rest (1 s): RMS height of the mesh's top surface about its
///          mean, in voxels, away from the walls; enclosed volume
///   sphere a ball of water simulated 0.3 s without gravity (a drop in free fall): RMS of the
///          vertices' distances from the centroid about their mean, in voxels; volume
///   sheet  a sheet two particles thick (a lattice): components and Euler characteristic
///          of the mesh (2 for one closed surface without holes), thickness
///   measure_anisotropy [SPACING=0.01 [RADIUS_FACTOR SMOOTHING MAX_STRETCH [INFLATION]]]
/// (the AnisotropySettings; their defaults otherwise).
/// Our marching cubes, voxel = spacing / 2: the isotropic density and the anisotropic one at
/// iso 0.5, and the anisotropic `surface` moved out by volume::flatSurfaceShift() (what
/// sph_sim's anisotropic frames hold and sph_surface meshes, "anisotropic, shifted").
#include "solver/Simulation.h"
#include "surfacing/MarchingCubes.h"
#include "surfacing/MeshStats.h"
#include "volume/Rasterize.h"
#include "volume/Surface.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <map>
#include <numeric>
#include <set>
#include <utility>
#include <vector>

namespace {

using namespace sph;

volume::AnisotropySettings gAnisotropy;
using surfacing::TriangleMesh;

struct Particles {
    std::vector<float> x;
    float h = 0, mass = 0, spacing = 0;
};

Particles fromSimulation(const Scene& scene, int frames) {
    Simulation sim(scene);
    for (int f = 0; f < frames; ++f)
        sim.advanceFrame();
    Particles p;
    for (const Vec3& x : sim.fluid().x)
        for (int a = 0; a < 3; ++a)
            p.x.push_back(x(a));
    p.h = sim.supportRadius();
    p.mass = sim.particleMass();
    p.spacing = scene.particleSpacing;
    return p;
}

/// The isotropic and anisotropic density at iso 0.5, and the shifted anisotropic surface.
enum class Kernel { Isotropic, Anisotropic, Shifted };

TriangleMesh mesh(const Particles& p, Kernel kernel) {
    volume::RasterSettings s;
    s.voxelSize = 0.5f * p.spacing;
    s.supportRadius = p.h;
    s.particleMass = p.mass;
    s.restDensity = 1000.0f;
    s.particleSpacing = p.spacing;
    s.kernel = kernel == Kernel::Isotropic ? volume::SurfaceKernel::Isotropic
                                           : volume::SurfaceKernel::Anisotropic;
    s.anisotropy = gAnisotropy;
    volume::ParticleView view;
    view.count = p.x.size() / 3;
    view.positions = p.x.data();
    const auto grid = volume::rasterizeDensity(view, s);
    if (kernel == Kernel::Shifted) {
        const auto surface = volume::surfaceFromDensity(
            *grid, 0.5f, 3.0f, volume::SurfaceMethod::Crossings, volume::flatSurfaceShift(s));
        return surfacing::marchingCubes(*surface, surfacing::settingsFor(*surface, 0.0f));
    }
    return surfacing::marchingCubes(*grid, surfacing::settingsFor(*grid, 0.5f));
}

/// The mean of @a v and the RMS of its deviations from it.
std::pair<double, double> meanAndRms(const std::vector<double>& v) {
    const double mean = std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
    double ss = 0;
    for (double x : v)
        ss += (x - mean) * (x - mean);
    return {mean, std::sqrt(ss / double(v.size()))};
}

const char* name(Kernel k) {
    return k == Kernel::Isotropic ? "isotropic"
                                  : k == Kernel::Anisotropic ? "anisotropic" : "anisotropic, shifted";
}

constexpr Kernel kKernels[] = {Kernel::Isotropic, Kernel::Anisotropic, Kernel::Shifted};

void pool(double d) {
    Scene s;
    s.name = "pool";
    s.particleSpacing = float(d);
    s.container = {Vec3(0, 0, 0), Vec3(0.3f, 0.3f, 0.2f)};
    FluidBlock b;
    b.shape.box = {Vec3(0, 0, 0), Vec3(0.3f, 0.15f, 0.2f)};
    s.fluidBlocks.push_back(b);
    s.time.fps = 10;
    const Particles p = fromSimulation(s, 10);
    const double voxel = 0.5 * d;
    std::printf("pool: %zu particles, spacing %g, 1 s from the hydrostatic start\n",
                p.x.size() / 3, d);
    std::printf("| kernel | top vertices | RMS height / voxel | max - min / voxel | volume, L |\n"
                "|---|---|---|---|---|\n");
    for (auto k : kKernels) {
        const TriangleMesh m = mesh(p, k);
        std::vector<double> y;
        for (std::size_t i = 0; i < m.points.size(); ++i) {
            const auto& q = m.points[i];
            if (m.normals[i][1] > 0.8f && q[0] > 0.05f && q[0] < 0.25f && q[2] > 0.05f &&
                q[2] < 0.15f && q[1] > 0.1f)
                y.push_back(q[1]);
        }
        const double rms = meanAndRms(y).second;
        const auto [lo, hi] = std::minmax_element(y.begin(), y.end());
        std::printf("| %s | %zu | %.3f | %.3f | %.4f |\n", name(k), y.size(), rms / voxel,
                    (*hi - *lo) / voxel,
                    surfacing::enclosedVolume(m) * 1000.0);
    }
}

void sphere(double d) {
    Scene s;
    s.name = "drop";
    s.particleSpacing = float(d);
    s.gravity = Vec3::Zero();
    s.container = {Vec3(0, 0, 0), Vec3(0.4f, 0.4f, 0.4f)};
    FluidBlock b;
    b.shape.kind = Shape::Kind::Sphere;
    b.shape.center = Vec3(0.2f, 0.2f, 0.2f);
    b.shape.radius = 0.08f;
    s.fluidBlocks.push_back(b);
    s.fluid.initialPressure = InitialPressure::Zero;
    s.time.fps = 10;
    const Particles p = fromSimulation(s, 3);
    const double voxel = 0.5 * d;
    std::printf("\nsphere: %zu particles, radius 0.08, spacing %g, 0.3 s without gravity\n",
                p.x.size() / 3, d);
    std::printf("| kernel | vertices | mean radius / voxel | RMS spread / voxel | volume, L |\n"
                "|---|---|---|---|---|\n");
    for (auto k : kKernels) {
        const TriangleMesh m = mesh(p, k);
        double c[3] = {0, 0, 0};
        for (const auto& q : m.points)
            for (int a = 0; a < 3; ++a)
                c[a] += q[a];
        for (double& v : c)
            v /= double(m.points.size());
        std::vector<double> r;
        for (const auto& q : m.points)
            r.push_back(std::sqrt((q[0] - c[0]) * (q[0] - c[0]) + (q[1] - c[1]) * (q[1] - c[1]) +
                                  (q[2] - c[2]) * (q[2] - c[2])));
        const auto [mean, rms] = meanAndRms(r);
        std::printf("| %s | %zu | %.3f | %.4f | %.4f |\n", name(k), m.points.size(),
                    mean / voxel, rms / voxel,
                    surfacing::enclosedVolume(m) * 1000.0);
    }
}

/// Connected components of the mesh (by shared vertices) and V - E + F.
std::pair<int, long> topology(const TriangleMesh& m) {
    std::vector<std::uint32_t> parent(m.points.size());
    std::iota(parent.begin(), parent.end(), 0u);
    auto find = [&](std::uint32_t a) {
        while (parent[a] != a)
            a = parent[a] = parent[parent[a]];
        return a;
    };
    std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
    for (const auto& t : m.triangles)
        for (int e = 0; e < 3; ++e) {
            const std::uint32_t a = t[e], b = t[(e + 1) % 3];
            edges.insert({std::min(a, b), std::max(a, b)});
            parent[find(a)] = find(b);
        }
    std::set<std::uint32_t> roots;
    for (std::uint32_t i = 0; i < m.points.size(); ++i)
        roots.insert(find(i));
    return {int(roots.size()),
            long(m.points.size()) - long(edges.size()) + long(m.triangles.size())};
}

void sheet(double d) {
    Particles p;
    p.spacing = float(d);
    p.h = float(2 * d);
    p.mass = float(1000.0 * d * d * d);
    const int n = 30;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < 2; ++j)
            for (int k = 0; k < n; ++k) {
                p.x.push_back(float(i * d));
                p.x.push_back(float(j * d));
                p.x.push_back(float(k * d));
            }
    const double voxel = 0.5 * d;
    std::printf("\nsheet: %d x 2 x %d particles, spacing %g (a lattice)\n", n, n, d);
    std::printf("| kernel | components | Euler characteristic | thickness at the middle / d | "
                "volume, L |\n|---|---|---|---|---|\n");
    for (auto k : kKernels) {
        const TriangleMesh m = mesh(p, k);
        const auto [components, euler] = topology(m);
        double lo = 1e9, hi = -1e9;
        const double mid = 0.5 * (n - 1) * d;
        for (const auto& q : m.points)
            if (std::abs(q[0] - mid) < voxel && std::abs(q[2] - mid) < voxel) {
                lo = std::min(lo, double(q[1]));
                hi = std::max(hi, double(q[1]));
            }
        std::printf("| %s | %d | %ld | %.3f | %.4f |\n", name(k), components, euler,
                    (hi - lo) / d, surfacing::enclosedVolume(m) * 1000.0);
    }
}

} // namespace

int main(int argc, char** argv) {
    try {
        const double d = argc > 1 ? std::atof(argv[1]) : 0.01;
        if (!(d > 0.002 && d < 0.1)) {
            std::fprintf(stderr, "usage: measure_anisotropy [SPACING in (0.002, 0.1)]\n");
            return 2;
        }
        if (argc > 4) {
            gAnisotropy.radiusFactor = float(std::atof(argv[2]));
            gAnisotropy.smoothing = float(std::atof(argv[3]));
            gAnisotropy.maxStretch = float(std::atof(argv[4]));
        }
        if (argc > 5)
            gAnisotropy.inflation = float(std::atof(argv[5]));
        std::printf("anisotropy: radius factor %g, smoothing %g, max stretch %g, inflation %g, "
                    "min neighbours %d\n", gAnisotropy.radiusFactor, gAnisotropy.smoothing,
                    gAnisotropy.maxStretch, gAnisotropy.inflation, gAnisotropy.minNeighbours);
        volume::RasterSettings s;
        s.voxelSize = float(0.5 * d);
        s.supportRadius = float(2 * d);
        s.particleSpacing = float(d);
        s.particleMass = float(1000.0 * d * d * d);
        s.kernel = volume::SurfaceKernel::Anisotropic;
        s.anisotropy = gAnisotropy;
        std::printf("flat-surface shift (h = 2 d, m = rho0 d^3): %.4f d\n", volume::flatSurfaceShift(s) / d);
        sheet(d);
        sphere(d);
        pool(d);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "measure_anisotropy: %s\n", e.what());
        return 1;
    }
}
