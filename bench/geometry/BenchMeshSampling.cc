// bench_mesh_sampling [LEVELS] [SPACING]: the time to make a mesh solid of an icosphere of
// 20 * 4^LEVELS triangles (default 6: 81,920) of radius 0.4 m, to fill it with fluid on the
// lattice of SPACING (default 0.01 m) and to sample it as an obstacle's boundary shell, each
// once, with the thread count TBB chooses. docs/performance.md, "Mesh shapes".
#include <geometry/MeshSolid.h>
#include <solver/Sampling.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>

using namespace sph;

namespace {

geometry::TriangleMesh icosphere(int levels, const Vec3& c, float r) {
    const double t = (1.0 + std::sqrt(5.0)) / 2.0;
    std::vector<Eigen::Vector3d> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                      {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                      {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    for (auto& p : v) p.normalize();
    std::vector<geometry::Triangle> f = {
        {0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9},  {5, 11, 4},
        {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6},  {3, 6, 8},
        {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
    for (int l = 0; l < levels; ++l) {
        std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
        auto middle = [&](std::uint32_t a, std::uint32_t b) {
            const auto key = std::minmax(a, b);
            if (auto it = mid.find(key); it != mid.end()) return it->second;
            v.push_back((v[a] + v[b]).normalized());
            return mid[key] = std::uint32_t(v.size() - 1);
        };
        std::vector<geometry::Triangle> g;
        for (const auto& x : f) {
            const std::uint32_t a = middle(x[0], x[1]), b = middle(x[1], x[2]), e = middle(x[2], x[0]);
            g.insert(g.end(), {{x[0], a, e}, {x[1], b, a}, {x[2], e, b}, {a, b, e}});
        }
        f.swap(g);
    }
    geometry::TriangleMesh m;
    for (const auto& p : v) m.vertices.push_back(c + r * p.cast<float>());
    m.triangles = f;
    return m;
}

double seconds(std::chrono::steady_clock::time_point since) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

} // namespace

int main(int argc, char** argv) {
    const int levels = argc > 1 ? std::atoi(argv[1]) : 6;
    const float spacing = argc > 2 ? float(std::atof(argv[2])) : 0.01f;
    const geometry::TriangleMesh mesh = icosphere(levels, Vec3(0.5f, 0.5f, 0.5f), 0.4f);
    auto t0 = std::chrono::steady_clock::now();
    auto solid = std::make_shared<geometry::MeshSolid>(mesh);
    const double build = seconds(t0);

    Scene s;
    s.particleSpacing = spacing;
    s.container = {Vec3::Zero(), Vec3::Ones()};
    s.fluid.initialPressure = InitialPressure::Zero;
    FluidBlock block;
    block.shape.kind = Shape::Kind::Mesh;
    block.shape.solid = solid;
    s.fluidBlocks.push_back(block);
    t0 = std::chrono::steady_clock::now();
    const std::size_t fluid = sampleFluid(s).size();
    const double fill = seconds(t0);

    s.fluidBlocks[0].shape = Shape();
    s.fluidBlocks[0].shape.box = {Vec3::Zero(), Vec3::Constant(0.05f)};
    Shape obstacle;
    obstacle.kind = Shape::Kind::Mesh;
    obstacle.solid = solid;
    s.obstacles.push_back(obstacle);
    t0 = std::chrono::steady_clock::now();
    const std::size_t boundary = sampleBoundary(s).size();
    const double shell = seconds(t0);
    std::printf("mesh of %zu triangles: solid %.2f s; fluid inside at spacing %g: %zu particles "
                "in %.2f s; boundary with it as an obstacle: %zu particles in %.2f s\n",
                mesh.triangles.size(), build, double(spacing), fluid, fill, boundary, shell);
}
