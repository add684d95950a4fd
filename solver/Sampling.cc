#include "Sampling.h"

#include "Kernels.h"
#include "NeighborGrid.h"
#include "StepContext.h"

#include <geometry/Solid.h>
#include <geometry/TriangleMesh.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <tuple>
#include <unordered_map>

namespace sph {
namespace {

/// Lattice index range [lo, hi) of cells whose centre cmin + (i + 1/2) d lies in [a, b].
std::array<long, 2> latticeRange(float cmin, float d, float a, float b) {
    const long lo = static_cast<long>(std::ceil((a - cmin) / d - 0.5f));
    const long hi = static_cast<long>(std::floor((b - cmin) / d - 0.5f)) + 1;
    return {lo, std::max(lo, hi)};
}

/// The scene's obstacles as solids where they are at t = 0, once per sampling pass.
std::vector<geometry::SolidPtr> obstacleSolids(const Scene& scene) {
    std::vector<geometry::SolidPtr> out;
    for (const Shape& o : scene.obstacles)
        out.push_back(solidAt(o, 0.0));
    return out;
}

/// Whether @a x lies within @a margin of any of @a solids (inside, or outside by less).
bool nearAny(const std::vector<geometry::SolidPtr>& solids, const Vec3& x, float margin) {
    for (const geometry::SolidPtr& o : solids)
        if (o->bandedDistance(x, 2 * margin) < margin)
            return true;
    return false;
}

constexpr long kOffset = 1L << 20;

std::uint64_t packKey(long i, long j, long k) {
    return (static_cast<std::uint64_t>(k + kOffset) << 42) |
           (static_cast<std::uint64_t>(j + kOffset) << 21) |
           static_cast<std::uint64_t>(i + kOffset);
}

/// The axis gravity points along and its sign (-1: towards container.min), or axis -1 when
/// gravity is zero or not along a coordinate axis.
std::array<int, 2> gravityAxis(const Vec3& g) {
    int axis = -1, nonzero = 0;
    for (int a = 0; a < 3; ++a)
        if (g[a] != 0.0f) { axis = a; ++nonzero; }
    if (nonzero != 1) return {-1, 0};
    return {axis, g[axis] < 0.0f ? -1 : 1};
}

/// Moves the lattice points `cells` (cell indices) of every run of fluid that rests on the
/// container or an obstacle into hydrostatic equilibrium along gravity; see InitialPressure.
void compressHydrostatically(const Scene& scene, std::vector<std::array<long, 3>>& cells,
                             std::vector<Vec3>& x) {
    // Plain copies, not structured bindings: the lambdas below capture them (C++17 does not
    // allow capturing a structured binding; clang rejects it).
    const std::array<int, 2> gravityDir = gravityAxis(scene.gravity);
    const int axis = gravityDir[0], down = gravityDir[1];
    if (axis < 0) return;
    const float d = scene.particleSpacing, half = 0.499f * d;
    const Vec3& cmin = scene.container.min;
    const double g = std::abs(scene.gravity[axis]);
    const int u = (axis + 1) % 3, w = (axis + 2) % 3;
    // The lattice cells along `axis` that lie in the container: [0, last].
    const long last = latticeRange(cmin[axis], d, cmin[axis], scene.container.max[axis] - half)[1] - 1;
    std::vector<std::size_t> order(cells.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        const auto& ca = cells[a];
        const auto& cb = cells[b];
        return std::tie(ca[u], ca[w], ca[axis]) < std::tie(cb[u], cb[w], cb[axis]);
    });
    const std::vector<geometry::SolidPtr> obstacles = obstacleSolids(scene);
    auto solidCell = [&](std::array<long, 3> c) {
        if (c[axis] < 0 || c[axis] > last) return true;
        const Vec3 p = cmin + d * Vec3(c[0] + 0.5f, c[1] + 0.5f, c[2] + 0.5f);
        return nearAny(obstacles, p, half);
    };
    for (std::size_t begin = 0; begin < order.size();) {
        // A run: consecutive cells along `axis` in one lattice column.
        std::size_t end = begin + 1;
        while (end < order.size() && cells[order[end]][u] == cells[order[begin]][u] &&
               cells[order[end]][w] == cells[order[begin]][w] &&
               cells[order[end]][axis] == cells[order[end - 1]][axis] + 1)
            ++end;
        const long lo = cells[order[begin]][axis], hi = cells[order[end - 1]][axis];
        std::array<long, 3> below = cells[order[begin]];
        below[axis] = down < 0 ? lo - 1 : hi + 1;
        if (solidCell(below)) {
            // The supported face stays; particles move towards it by the compression of the
            // fluid between them and the run's free end.
            const double face = cmin[axis] + d * (down < 0 ? lo : hi + 1);
            const double height = compressedDepth(d * (hi - lo + 1), g, scene.fluid);
            for (std::size_t r = begin; r < end; ++r) {
                const long c = cells[order[r]][axis];
                const double restDepth = d * (down < 0 ? hi - c + 0.5 : c - lo + 0.5);
                const double fromFace = height - compressedDepth(restDepth, g, scene.fluid);
                x[order[r]][axis] = static_cast<float>(face - down * fromFace);
            }
        }
        begin = end;
    }
}

} // namespace

double compressedDepth(double restDepth, double gravity, const FluidSettings& fluid) {
    const double gamma = fluid.taitGamma;
    const double k = gamma * gravity / (double(fluid.speedOfSound) * fluid.speedOfSound);
    if (k * restDepth < 1e-12) return restDepth;
    const double e = (gamma + 1.0) / gamma;
    return (std::pow(1.0 + k * restDepth * e, 1.0 / e) - 1.0) / k;
}

std::vector<Vec3> sampleFluid(const Scene& scene) {
    const float d = scene.particleSpacing;
    const Vec3& cmin = scene.container.min;
    // A hair under d/2, so that lattice points exactly d/2 from a container wall or an
    // obstacle face stay whatever the rounding (tests Sampling.ContainerFilledUpToEveryWall,
    // Sampling.ObstacleOnCellFacesRemovesOnlyItsCells).
    const float half = 0.499f * d;
    std::vector<std::uint64_t> keys;
    const std::vector<geometry::SolidPtr> obstacles = obstacleSolids(scene);
    for (const FluidBlock& block : scene.fluidBlocks) {
        const geometry::SolidPtr solid = solidOf(block.shape);
        const Box b = solid->bounds();
        std::array<std::array<long, 2>, 3> r;
        for (int a = 0; a < 3; ++a)
            r[a] = latticeRange(cmin[a], d, std::max(b.min[a], cmin[a]),
                                std::min(b.max[a], scene.container.max[a] - half));
        for (long k = r[2][0]; k < r[2][1]; ++k)
            for (long j = r[1][0]; j < r[1][1]; ++j)
                for (long i = r[0][0]; i < r[0][1]; ++i) {
                    const Vec3 x = cmin + d * Vec3(i + 0.5f, j + 0.5f, k + 0.5f);
                    if (!inBlock(block.shape, *solid, x) || nearAny(obstacles, x, half))
                        continue;
                    keys.push_back(packKey(i, j, k));
                }
    }
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    std::vector<Vec3> out;
    std::vector<std::array<long, 3>> cells;
    out.reserve(keys.size());
    cells.reserve(keys.size());
    constexpr std::uint64_t kMask = (1u << 21) - 1;
    for (std::uint64_t key : keys) {
        const long i = static_cast<long>(key & kMask) - kOffset;
        const long j = static_cast<long>((key >> 21) & kMask) - kOffset;
        const long k = static_cast<long>(key >> 42) - kOffset;
        out.push_back(cmin + d * Vec3(i + 0.5f, j + 0.5f, k + 0.5f));
        cells.push_back({i, j, k});
    }
    // An incompressible solver starts from the uncompressed lattice and its own pressures.
    if (scene.fluid.initialPressure == InitialPressure::Hydrostatic &&
        scene.pressure.solver == PressureSolverKind::Wcsph)
        compressHydrostatically(scene, cells, out);
    return out;
}

bool inBlock(const Shape& shape, const geometry::Solid& solid, const Vec3& x) {
    // A box block holds the lattice points of [min, max) (blocks side by side share no point);
    // every other shape those strictly inside.
    if (shape.kind == Shape::Kind::Box)
        return (x.array() >= shape.box.min.array()).all() && (x.array() < shape.box.max.array()).all();
    return solid.inside(x);
}

double estimateFluidParticles(const Scene& scene) {
    const double d = scene.particleSpacing;
    double n = 0;
    for (const FluidBlock& block : scene.fluidBlocks) {
        const Box b = solidOf(block.shape)->bounds();
        double cells = 1;
        for (int a = 0; a < 3; ++a) cells *= std::floor(std::max(0.0, double(b.max[a] - b.min[a])) / d) + 1;
        n += cells;
    }
    return n;
}

int boundaryLayers(const Scene& scene) {
    return std::max(1, static_cast<int>(std::ceil(scene.kernelRadiusFactor - 1e-4f)));
}

std::vector<Vec3> boundaryNormals(const Scene& scene, const std::vector<Vec3>& boundary,
                                  const std::vector<int>& obstacleOf) {
    if (obstacleOf.size() != boundary.size())
        throw std::invalid_argument("boundaryNormals: one obstacle index per particle");
    const Box& c = scene.container;
    std::vector<Vec3> n(boundary.size(), Vec3::Zero());
    forEachParticle(boundary.size(), [&](std::size_t k) {
        // Obstacles carry none: where one meets the container (a paddle's faces against the
        // floor and the side walls) its particles stood for faces the fluid never sees, and
        // the mixture of projected and whole gradients pushed the fluid along its face
        // (docs/physics.md, "Free-slip walls").
        if (obstacleOf[k] >= 0)
            return;
        const Vec3& x = boundary[k];
        int beyond = 0;
        Vec3 normal = Vec3::Zero();
        for (int a = 0; a < 3; ++a) {
            if (x[a] < c.min[a]) {
                normal[a] = 1.0f;
                ++beyond;
            } else if (x[a] > c.max[a]) {
                normal[a] = -1.0f;
                ++beyond;
            }
        }
        if (beyond == 1)
            n[k] = normal;
    });
    return n;
}

std::vector<Vec3> sampleBoundary(const Scene& scene, std::vector<int>* obstacleOf) {
    const float d = scene.particleSpacing;
    const long layers = boundaryLayers(scene);
    const Box& c = scene.container;
    std::vector<Vec3> out;

    // Container walls: per axis, n cells of (slightly stretched) spacing inside, and
    // `layers` cells of spacing d beyond each wall, so every wall is covered evenly.
    std::array<long, 3> n;
    std::array<float, 3> dInside;
    for (int a = 0; a < 3; ++a) {
        const float len = c.max[a] - c.min[a];
        n[a] = std::max(1L, std::lround(len / d));
        dInside[a] = len / n[a];
    }
    auto coord = [&](int a, long i) {
        if (i < 0) return c.min[a] + (i + 0.5f) * d;
        if (i >= n[a]) return c.max[a] + (i - n[a] + 0.5f) * d;
        return c.min[a] + (i + 0.5f) * dInside[a];
    };
    for (long k = -layers; k < n[2] + layers; ++k)
        for (long j = -layers; j < n[1] + layers; ++j)
            for (long i = -layers; i < n[0] + layers; ++i) {
                const bool inside = i >= 0 && i < n[0] && j >= 0 && j < n[1] && k >= 0 && k < n[2];
                // No wall beyond an open face (its edges and corners with the other walls
                // neither): the fluid flows out there.
                const long idx[3] = {i, j, k};
                bool beyondOpen = false;
                for (int a = 0; a < 3; ++a)
                    beyondOpen = beyondOpen || (idx[a] < 0 && scene.open(a, false)) ||
                                 (idx[a] >= n[a] && scene.open(a, true));
                if (!inside && !beyondOpen) out.emplace_back(coord(0, i), coord(1, j), coord(2, k));
            }
    if (obstacleOf)
        obstacleOf->assign(out.size(), -1);

    // Obstacles: lattice points inside the solid within `layers` spacings of its surface, or
    // points on its surface.
    const float depth = layers * d;
    for (std::size_t index = 0; index < scene.obstacles.size(); ++index) {
        const geometry::SolidPtr o = solidOf(scene.obstacles[index]);
        if (scene.obstacles[index].sampling == Shape::Sampling::Surface) {
            const std::vector<Vec3> surface = sampleSurface(*o, d, static_cast<int>(layers));
            out.insert(out.end(), surface.begin(), surface.end());
            if (obstacleOf)
                obstacleOf->resize(out.size(), static_cast<int>(index));
            continue;
        }
        const Box b = o->bounds();
        std::array<std::array<long, 2>, 3> r;
        for (int a = 0; a < 3; ++a) r[a] = latticeRange(c.min[a], d, b.min[a], b.max[a]);
        for (long k = r[2][0]; k < r[2][1]; ++k)
            for (long j = r[1][0]; j < r[1][1]; ++j)
                for (long i = r[0][0]; i < r[0][1]; ++i) {
                    const Vec3 x = c.min + d * Vec3(i + 0.5f, j + 0.5f, k + 0.5f);
                    const float sd = o->bandedDistance(x, 2 * depth);
                    if (sd < 0.0f && sd >= -depth) {
                        out.push_back(x);
                        if (obstacleOf)
                            obstacleOf->push_back(static_cast<int>(index));
                    }
                }
    }
    return out;
}

std::vector<Vec3> sampleSurface(const geometry::Solid& solid, float d, int layers) {
    const geometry::TriangleMesh mesh = solid.surfaceMesh(d);
    // Points of the surface: a barycentric grid of at most d on every triangle, put on the
    // solid's own surface (a sphere's, not its icosphere's), with the normal there.
    // On the surface closest() cannot tell the normal from the sign of a zero distance: there
    // the triangle's own normal is taken, turned outwards by asking the solid once. Each
    // triangle's candidates of every layer are made in parallel, in the triangle's slot.
    // Layer k lies (k + 1/2) d inside the surface, and a point must land at least d / 4
    // inside the solid (layer 0: a point of a convex edge moved along one face's normal lands
    // on the other face; walls down to d / 2 thick keep their middle sheet), a point of a
    // deeper layer d / 2 (else its wall is too thin for it).
    const std::size_t nt = mesh.triangles.size();
    std::vector<std::vector<Vec3>> perTriangle(nt * std::size_t(layers));
    forEachParticle(nt, [&](std::size_t ti) {
        const geometry::Triangle& t = mesh.triangles[ti];
        const Vec3 a = mesh.vertices[t[0]], b = mesh.vertices[t[1]], c = mesh.vertices[t[2]];
        const Vec3 cross = (b - a).cross(c - a);
        if (!(cross.norm() > 0.0f))
            return; // degenerate
        Vec3 normal = cross.normalized();
        const Vec3 centre = (a + b + c) / 3.0f;
        if (solid.signedDistance(centre + normal * (0.25f * d)) <
            solid.signedDistance(centre - normal * (0.25f * d)))
            normal = -normal;
        const float longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
        const int n = std::max(1, static_cast<int>(std::ceil(longest / d)));
        for (int i = 0; i <= n; ++i)
            for (int j = 0; i + j <= n; ++j) {
                geometry::SurfacePoint p =
                    solid.closest(a + (b - a) * (float(i) / n) + (c - a) * (float(j) / n));
                if (!(std::abs(p.distance) > 1e-3f * d))
                    p.normal = normal;
                for (int layer = 0; layer < layers; ++layer) {
                    const Vec3 x = p.point - p.normal * ((layer + 0.5f) * d);
                    if (solid.signedDistance(x) <= (layer > 0 ? -0.5f : -0.25f) * d)
                        perTriangle[std::size_t(layer) * nt + ti].push_back(x);
                }
            }
    });
    // Thinned on a hash grid of cells d / 2, layer by layer in the mesh's order: a point
    // closer than d / 2 to one kept is dropped (shared edges and vertices, slivers, a dense
    // mesh, the two faces of a thin wall meeting).
    const float r = 0.5f * d, r2 = r * r;
    auto cellOf = [r](const Vec3& x) {
        return std::array<long, 3>{static_cast<long>(std::floor(x.x() / r)),
                                   static_cast<long>(std::floor(x.y() / r)),
                                   static_cast<long>(std::floor(x.z() / r))};
    };
    auto key = [](long i, long j, long k) {
        return (std::uint64_t(i & 0x1fffff) << 42) | (std::uint64_t(j & 0x1fffff) << 21) |
               std::uint64_t(k & 0x1fffff);
    };
    std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> grid;
    std::vector<Vec3> kept;
    for (const std::vector<Vec3>& points : perTriangle)
        for (const Vec3& x : points) {
            const std::array<long, 3> cell = cellOf(x);
            bool near = false;
            for (long k = cell[2] - 1; k <= cell[2] + 1 && !near; ++k)
                for (long j = cell[1] - 1; j <= cell[1] + 1 && !near; ++j)
                    for (long i = cell[0] - 1; i <= cell[0] + 1 && !near; ++i) {
                        const auto it = grid.find(key(i, j, k));
                        if (it == grid.end())
                            continue;
                        for (std::uint32_t q : it->second)
                            near = near || (kept[q] - x).squaredNorm() < r2;
                    }
            if (near)
                continue;
            grid[key(cell[0], cell[1], cell[2])].push_back(static_cast<std::uint32_t>(kept.size()));
            kept.push_back(x);
        }
    return kept;
}

std::vector<float> boundaryVolumes(const std::vector<Vec3>& boundary, float h) {
    const Kernels kernels(h);
    Box bounds{Vec3::Constant(std::numeric_limits<float>::max()),
               Vec3::Constant(-std::numeric_limits<float>::max())};
    for (const Vec3& x : boundary) {
        bounds.min = bounds.min.cwiseMin(x);
        bounds.max = bounds.max.cwiseMax(x);
    }
    std::vector<float> volume(boundary.size(), 0.0f);
    if (boundary.empty())
        return volume;
    NeighborGrid grid(bounds.expanded(h), h);
    std::vector<std::uint32_t> order;
    grid.sort(boundary, order);
    std::vector<Vec3> sorted(boundary.size());
    for (std::size_t i = 0; i < order.size(); ++i)
        sorted[i] = boundary[order[i]];
    NeighborLists lists;
    grid.buildLists(sorted, sorted, h, lists);
    forEachParticle(sorted.size(), [&](std::size_t i) {
        float sum = 0.0f;
        const std::uint32_t* nb = lists.data(i);
        for (std::uint32_t c = 0; c < lists.count(i); ++c)
            sum += kernels.poly6((sorted[i] - sorted[nb[c]]).squaredNorm());
        volume[order[i]] = 1.0f / sum;
    });
    return volume;
}

float surfaceBoundaryScale(float h, float d, int layers) {
    const Kernels k(h);
    const int reach = static_cast<int>(std::ceil(h / d)) + layers + 1;
    // A flat wall: `layers` sheets of the boundary at heights 0, -d, ..., the fluid's lattice
    // at heights d, 2d, ..., the fluid particle p at height d, all on the square lattice.
    double lattice = 0.0, boundaryAtTop = 0.0, boundaryAtP = 0.0, fluidAtP = 0.0;
    for (int z = -reach; z <= reach; ++z)
        for (int y = -reach; y <= reach; ++y)
            for (int x = -reach; x <= reach; ++x) {
                const float w = k.poly6(d * d * static_cast<float>(x * x + y * y + z * z));
                lattice += w;
                const bool sheet = z <= 0 && z > -layers; // offset from a point of the top sheet
                if (sheet) boundaryAtTop += w;
                if (z <= -1 && z > -1 - layers) boundaryAtP += w; // offset p - boundary point
                if (z >= 0) fluidAtP += w;                        // offset p - fluid point
            }
    // rho(p) / rho0 = fluidAtP / lattice + gamma V sum_b W = 1, V = 1 / boundaryAtTop.
    return static_cast<float>((1.0 - fluidAtP / lattice) * boundaryAtTop / boundaryAtP);
}

double estimateBoundaryParticles(const Scene& scene) {
    const double d = scene.particleSpacing;
    const double layers = boundaryLayers(scene);
    const Box& c = scene.container;
    double inner = 1, outer = 1;
    for (int a = 0; a < 3; ++a) {
        const double cells = std::max(1.0, std::round((c.max[a] - c.min[a]) / d));
        inner *= cells;
        outer *= cells + 2 * layers;
    }
    double n = outer - inner;
    for (const Shape& o : scene.obstacles) {
        if (o.sampling == Shape::Sampling::Surface) {
            // No two closer than d / 2: at most about 4.6 / d^2 a square metre and layer.
            n += 5.0 * layers *
                 geometry::surfaceArea(solidOf(o)->surfaceMesh(scene.particleSpacing)) / (d * d);
            continue;
        }
        const Box b = solidOf(o)->bounds();
        double cells = 1;
        for (int a = 0; a < 3; ++a) cells *= std::floor(std::max(0.0, double(b.max[a] - b.min[a])) / d) + 1;
        n += cells;
    }
    return n;
}

} // namespace sph
