// bench_mesh_sampling [LEVELS] [SPACING]: the time to make a mesh solid of an icosphere of
// 20 * 4^LEVELS triangles (default 6: 81,920) of radius 0.4 m, to fill it with fluid on the
// lattice of SPACING (default 0.01 m) and to sample it as an obstacle's boundary shell (on
// the lattice, and on the surface: `boundary: "surface"`), each once, with the thread count TBB chooses. docs/performance.md, "Mesh shapes".
#include <geometry/MeshSolid.h>
#include <solver/Sampling.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

using namespace sph;

namespace {

double seconds(std::chrono::steady_clock::time_point since) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

} // namespace

int main(int argc, char** argv) {
    const int levels = argc > 1 ? std::atoi(argv[1]) : 6;
    const float spacing = argc > 2 ? float(std::atof(argv[2])) : 0.01f;
    const geometry::TriangleMesh mesh = geometry::icosphere(levels, Vec3(0.5f, 0.5f, 0.5f), 0.4f);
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
    s.obstacles[0].sampling = Shape::Sampling::Surface;
    t0 = std::chrono::steady_clock::now();
    const std::size_t surface = sampleBoundary(s).size();
    const double sheets = seconds(t0);
    std::printf("mesh of %zu triangles: solid %.2f s; fluid inside at spacing %g: %zu particles "
                "in %.2f s; boundary with it as an obstacle: %zu particles in %.2f s (lattice), "
                "%zu in %.2f s (surface)\n",
                mesh.triangles.size(), build, double(spacing), fluid, fill, boundary, shell,
                surface, sheets);
}
