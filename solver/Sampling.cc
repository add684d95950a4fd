#include "Sampling.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace sph {
namespace {

/// Lattice index range [lo, hi) of cells whose centre cmin + (i + 1/2) d lies in [a, b].
std::array<long, 2> latticeRange(float cmin, float d, float a, float b) {
    const long lo = static_cast<long>(std::ceil((a - cmin) / d - 0.5f));
    const long hi = static_cast<long>(std::floor((b - cmin) / d - 0.5f)) + 1;
    return {lo, std::max(lo, hi)};
}

bool insideShape(const Shape& s, const Vec3& x, float inflate) {
    if (s.kind == Shape::Kind::Sphere) {
        const float r = s.radius + inflate;
        return (x - s.center).squaredNorm() < r * r;
    }
    return (x.array() > (s.box.min.array() - inflate)).all() &&
           (x.array() < (s.box.max.array() + inflate)).all();
}

Box shapeBounds(const Shape& s) {
    if (s.kind == Shape::Kind::Sphere)
        return {s.center - Vec3::Constant(s.radius), s.center + Vec3::Constant(s.radius)};
    return s.box;
}

std::uint64_t packKey(long i, long j, long k) {
    constexpr long kOffset = 1L << 20;
    return (static_cast<std::uint64_t>(k + kOffset) << 42) |
           (static_cast<std::uint64_t>(j + kOffset) << 21) |
           static_cast<std::uint64_t>(i + kOffset);
}

} // namespace

std::vector<Vec3> sampleFluid(const Scene& scene) {
    const float d = scene.particleSpacing;
    const Vec3& cmin = scene.container.min;
    // A hair under d/2, so that lattice points exactly d/2 from a container wall or an
    // obstacle face stay whatever the rounding (tests Sampling.ContainerFilledUpToEveryWall,
    // Sampling.ObstacleOnCellFacesRemovesOnlyItsCells).
    const float half = 0.499f * d;
    std::vector<std::uint64_t> keys;
    for (const FluidBlock& block : scene.fluidBlocks) {
        const Box b = shapeBounds(block.shape);
        std::array<std::array<long, 2>, 3> r;
        for (int a = 0; a < 3; ++a)
            r[a] = latticeRange(cmin[a], d, std::max(b.min[a], cmin[a]),
                                std::min(b.max[a], scene.container.max[a] - half));
        for (long k = r[2][0]; k < r[2][1]; ++k)
            for (long j = r[1][0]; j < r[1][1]; ++j)
                for (long i = r[0][0]; i < r[0][1]; ++i) {
                    const Vec3 x = cmin + d * Vec3(i + 0.5f, j + 0.5f, k + 0.5f);
                    if (block.shape.kind == Shape::Kind::Sphere && !insideShape(block.shape, x, 0))
                        continue;
                    if (block.shape.kind == Shape::Kind::Box &&
                        ((x.array() >= b.max.array()).any() || (x.array() < b.min.array()).any()))
                        continue;
                    bool blocked = false;
                    for (const Shape& o : scene.obstacles) blocked = blocked || insideShape(o, x, half);
                    if (!blocked) keys.push_back(packKey(i, j, k));
                }
    }
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    std::vector<Vec3> out;
    out.reserve(keys.size());
    constexpr long kOffset = 1L << 20;
    constexpr std::uint64_t kMask = (1u << 21) - 1;
    for (std::uint64_t key : keys) {
        const long i = static_cast<long>(key & kMask) - kOffset;
        const long j = static_cast<long>((key >> 21) & kMask) - kOffset;
        const long k = static_cast<long>(key >> 42) - kOffset;
        out.push_back(cmin + d * Vec3(i + 0.5f, j + 0.5f, k + 0.5f));
    }
    return out;
}

double estimateFluidParticles(const Scene& scene) {
    const double d = scene.particleSpacing;
    double n = 0;
    for (const FluidBlock& block : scene.fluidBlocks) {
        const Box b = shapeBounds(block.shape);
        double cells = 1;
        for (int a = 0; a < 3; ++a) cells *= std::floor(std::max(0.0, double(b.max[a] - b.min[a])) / d) + 1;
        n += cells;
    }
    return n;
}

int boundaryLayers(const Scene& scene) {
    return std::max(1, static_cast<int>(std::ceil(scene.kernelRadiusFactor - 1e-4f)));
}

std::vector<Vec3> sampleBoundary(const Scene& scene) {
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
                if (!inside) out.emplace_back(coord(0, i), coord(1, j), coord(2, k));
            }

    // Obstacles: lattice points inside the solid within `layers` spacings of its surface.
    const float depth = layers * d;
    for (const Shape& o : scene.obstacles) {
        const Box b = shapeBounds(o);
        std::array<std::array<long, 2>, 3> r;
        for (int a = 0; a < 3; ++a) r[a] = latticeRange(c.min[a], d, b.min[a], b.max[a]);
        for (long k = r[2][0]; k < r[2][1]; ++k)
            for (long j = r[1][0]; j < r[1][1]; ++j)
                for (long i = r[0][0]; i < r[0][1]; ++i) {
                    const Vec3 x = c.min + d * Vec3(i + 0.5f, j + 0.5f, k + 0.5f);
                    if (!insideShape(o, x, 0.0f) || insideShape(o, x, -depth)) continue;
                    out.push_back(x);
                }
    }
    return out;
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
        const Box b = shapeBounds(o);
        double cells = 1;
        for (int a = 0; a < 3; ++a) cells *= std::floor(std::max(0.0, double(b.max[a] - b.min[a])) / d) + 1;
        n += cells;
    }
    return n;
}

} // namespace sph
