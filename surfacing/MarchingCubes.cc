#include "MarchingCubes.h"

#include "Errors.h"
#include "McTables.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <bitset>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace sph::surfacing {

namespace {

using openvdb::Coord;
using LeafT = openvdb::FloatTree::LeafNodeType;
constexpr int kDim = 8; // LeafT::DIM

// A leaf's values from -1 to 9 in each axis (cell corners 0..8 and their central-difference
// neighbours), read through an accessor from the leaf and its 26 neighbours.
constexpr int kBlock = kDim + 3;
inline int blockIndex(int i, int j, int k) {
    return ((i + 1) * kBlock + (j + 1)) * kBlock + k + 1;
}

// Keeps vertices off the cell corners, so no triangle is degenerate: three points strictly
// inside three different edges of a cube are never collinear.
constexpr float kEdgeMargin = 1e-4f;

/// Where the work of one "owner" leaf (cells and edges whose minimum corner lies in it) goes.
struct OwnerLeaf {
    Coord origin;
    std::uint64_t edgeBits[3][kDim] = {};  // crossed owned edges: [axis][x] bit (y*8 + z)
    std::uint32_t wordStart[3][kDim] = {}; // vertices before word [axis][x] in this leaf
    std::uint32_t vertexCount = 0;
    std::uint32_t triangleCount = 0;
    std::size_t firstVertex = 0;
    std::size_t firstTriangle = 0;

    std::uint32_t localVertex(int axis, int x, int y, int z) const {
        const int bit = y * kDim + z;
        const std::uint64_t below = edgeBits[axis][x] & ((std::uint64_t(1) << bit) - 1);
        return wordStart[axis][x] + static_cast<std::uint32_t>(std::bitset<64>(below).count());
    }
};

class BlockReader {
public:
    BlockReader(const openvdb::FloatGrid& grid, const MarchingCubesSettings& s)
        : mAcc(grid.tree()), mSign(s.levelSet ? -1.0f : 1.0f), mLevelSet(s.levelSet) {}

    /// Fill @a block with the signed values (inside is > iso after the sign) around @a origin.
    void read(const Coord& origin, float* block) {
        for (int dx = -1; dx <= 1; ++dx) {
            for (int dy = -1; dy <= 1; ++dy) {
                for (int dz = -1; dz <= 1; ++dz) {
                    readPart(origin, dx, dy, dz, block);
                }
            }
        }
    }

private:
    static void range(int d, int& lo, int& hi) {
        // Block coordinates (relative to the owner's origin) covered by neighbour d.
        if (d < 0) {
            lo = -1;
            hi = -1;
        } else if (d == 0) {
            lo = 0;
            hi = kDim - 1;
        } else {
            lo = kDim;
            hi = kDim + 1;
        }
    }

    void readPart(const Coord& origin, int dx, int dy, int dz, float* block) {
        int x0, x1, y0, y1, z0, z1;
        range(dx, x0, x1);
        range(dy, y0, y1);
        range(dz, z0, z1);
        const Coord nbOrigin = origin.offsetBy(dx * kDim, dy * kDim, dz * kDim);
        if (const LeafT* leaf = mAcc.probeConstLeaf(nbOrigin)) {
            const float* data = leaf->buffer().data();
            const auto& mask = leaf->getValueMask();
            if (mLevelSet || mask.isOn()) {
                // Every value counts: a plain copy, row by row.
                for (int i = x0; i <= x1; ++i) {
                    for (int j = y0; j <= y1; ++j) {
                        const float* src = data + (((i - dx * kDim) << 6) | ((j - dy * kDim) << 3));
                        float* dst = block + blockIndex(i, j, 0);
                        for (int k = z0; k <= z1; ++k)
                            dst[k] = mSign * src[k - dz * kDim];
                    }
                }
                return;
            }
            for (int i = x0; i <= x1; ++i) {
                for (int j = y0; j <= y1; ++j) {
                    for (int k = z0; k <= z1; ++k) {
                        const openvdb::Index n = LeafT::coordToOffset(
                            Coord(i - dx * kDim, j - dy * kDim, k - dz * kDim));
                        float v = data[n];
                        if (!mLevelSet && !mask.isOn(n))
                            v = 0.0f;
                        block[blockIndex(i, j, k)] = mSign * v;
                    }
                }
            }
            return;
        }
        // No leaf: the region is one tile (active tiles were voxelized beforehand, so for a
        // fog volume it is background 0; a level set keeps the tile's value).
        const float v = mLevelSet ? mSign * mAcc.getValue(nbOrigin) : 0.0f;
        for (int i = x0; i <= x1; ++i)
            for (int j = y0; j <= y1; ++j)
                for (int k = z0; k <= z1; ++k)
                    block[blockIndex(i, j, k)] = v;
    }

    openvdb::FloatGrid::ConstAccessor mAcc;
    float mSign;
    bool mLevelSet;
};

inline int axisStep(int axis) {
    return axis == 0 ? kBlock * kBlock : (axis == 1 ? kBlock : 1);
}

inline int cubeIndexAt(const float* block, int i, int j, int k, float iso) {
    int index = 0;
    for (int c = 0; c < 8; ++c) {
        const int* o = mc::kCornerOffset[c];
        if (block[blockIndex(i + o[0], j + o[1], k + o[2])] > iso)
            index |= 1 << c;
    }
    return index;
}

/// Triangles per case, as a flat table for the counting pass.
const std::array<std::uint8_t, 256>& triangleCounts() {
    static const std::array<std::uint8_t, 256> counts = [] {
        std::array<std::uint8_t, 256> c{};
        for (int i = 0; i < 256; ++i)
            c[std::size_t(i)] = std::uint8_t(mc::triangleCount(i));
        return c;
    }();
    return counts;
}

/// Pass 1: which owned edges are crossed, and how many triangles the owned cells make.
void countLeaf(OwnerLeaf& leaf, const float* block, float iso) {
    std::uint32_t vertices = 0;
    for (int axis = 0; axis < 3; ++axis) {
        const int step = axisStep(axis);
        for (int x = 0; x < kDim; ++x) {
            std::uint64_t bits = 0;
            for (int y = 0; y < kDim; ++y) {
                for (int z = 0; z < kDim; ++z) {
                    const int n = blockIndex(x, y, z);
                    if ((block[n] > iso) != (block[n + step] > iso)) {
                        bits |= std::uint64_t(1) << (y * kDim + z);
                    }
                }
            }
            leaf.edgeBits[axis][x] = bits;
            leaf.wordStart[axis][x] = vertices;
            vertices += static_cast<std::uint32_t>(std::bitset<64>(bits).count());
        }
    }
    leaf.vertexCount = vertices;
    std::uint32_t triangles = 0;
    const std::array<std::uint8_t, 256>& counts = triangleCounts();
    for (int x = 0; x < kDim; ++x)
        for (int y = 0; y < kDim; ++y)
            for (int z = 0; z < kDim; ++z)
                triangles += counts[std::size_t(cubeIndexAt(block, x, y, z, iso))];
    leaf.triangleCount = triangles;
}

inline openvdb::Vec3d gradientAt(const float* block, int n) {
    // Central differences in index space (seed eqs. 22-24); the map turns them into world.
    const int sx = kBlock * kBlock, sy = kBlock;
    return openvdb::Vec3d(0.5 * (block[n + sx] - block[n - sx]),
                          0.5 * (block[n + sy] - block[n - sy]),
                          0.5 * (block[n + 1] - block[n - 1]));
}

constexpr std::size_t kNoLeaf = std::numeric_limits<std::size_t>::max();

/// Index space -> world: the map itself, or for linear maps (the usual case) its matrix.
struct IndexToWorld {
    explicit IndexToWorld(const openvdb::math::MapBase& map) : mMap(&map), mLinear(map.isLinear()) {
        mOrigin = map.applyMap(openvdb::Vec3d(0.0));
        for (int a = 0; a < 3; ++a) {
            openvdb::Vec3d e(0.0);
            e[a] = 1.0;
            mAxis[a] = map.applyMap(e) - mOrigin;
            mIjt[a] = map.applyIJT(e, openvdb::Vec3d(0.0));
        }
    }
    openvdb::Vec3d point(const openvdb::Vec3d& ijk) const {
        if (!mLinear)
            return mMap->applyMap(ijk);
        return mOrigin + mAxis[0] * ijk[0] + mAxis[1] * ijk[1] + mAxis[2] * ijk[2];
    }
    /// An index-space gradient as a world-space one (inverse transpose of the Jacobian).
    openvdb::Vec3d gradient(const openvdb::Vec3d& g, const openvdb::Vec3d& ijk) const {
        if (!mLinear)
            return mMap->applyIJT(g, ijk);
        return mIjt[0] * g[0] + mIjt[1] * g[1] + mIjt[2] * g[2];
    }
    /// The Jacobian's determinant is negative (the map mirrors).
    bool mirrors() const { return mAxis[0].dot(mAxis[1].cross(mAxis[2])) < 0.0; }

    const openvdb::math::MapBase* mMap;
    bool mLinear;
    openvdb::Vec3d mOrigin, mAxis[3], mIjt[3];
};

struct MeshContext {
    const IndexToWorld* map;
    float iso;
    bool flipWinding;
    const std::vector<OwnerLeaf>* leaves;
    TriangleMesh* mesh;
};

/// Pass 2: vertices of the owned crossed edges, then the triangles of the owned cells.
void meshLeaf(std::size_t leafIndex, const std::size_t neighbours[8], const float* block,
              const MeshContext& ctx) {
    const std::vector<OwnerLeaf>& leaves = *ctx.leaves;
    const OwnerLeaf& leaf = leaves[leafIndex];
    TriangleMesh& mesh = *ctx.mesh;
    std::size_t v = leaf.firstVertex;
    for (int axis = 0; axis < 3; ++axis) {
        const int step = axisStep(axis);
        for (int x = 0; x < kDim; ++x) {
            std::uint64_t bits = leaf.edgeBits[axis][x];
            while (bits) {
                const int bit = __builtin_ctzll(bits);
                bits &= bits - 1;
                const int y = bit / kDim, z = bit % kDim;
                const int n = blockIndex(x, y, z);
                const float a = block[n], b = block[n + step];
                float t = (ctx.iso - a) / (b - a);
                t = std::min(std::max(t, kEdgeMargin), 1.0f - kEdgeMargin);
                openvdb::Vec3d ijk(leaf.origin.x() + x, leaf.origin.y() + y, leaf.origin.z() + z);
                ijk[axis] += t;
                const openvdb::Vec3d pos = ctx.map->point(ijk);
                openvdb::Vec3d g =
                    gradientAt(block, n) * (1.0 - t) + gradientAt(block, n + step) * t;
                if (g.lengthSqr() < 1e-24) {
                    // Flat field at both ends: point along the edge, from inside to outside.
                    g = openvdb::Vec3d(0.0);
                    g[axis] = (b > a) ? 1.0 : -1.0;
                }
                openvdb::Vec3d normal = -ctx.map->gradient(g, ijk);
                normal.normalize();
                mesh.points[v] = {float(pos[0]), float(pos[1]), float(pos[2])};
                mesh.normals[v] = {float(normal[0]), float(normal[1]), float(normal[2])};
                ++v;
            }
        }
    }

    std::size_t tri = leaf.firstTriangle;
    for (int x = 0; x < kDim; ++x) {
        for (int y = 0; y < kDim; ++y) {
            for (int z = 0; z < kDim; ++z) {
                const int cube = cubeIndexAt(block, x, y, z, ctx.iso);
                const std::int8_t* row = mc::kTriTable[cube];
                for (int t = 0; t < 15 && row[t] >= 0; t += 3) {
                    std::uint32_t idx[3];
                    for (int c = 0; c < 3; ++c) {
                        const int* e = mc::kEdgeStart[row[t + c]];
                        const int px = x + e[0], py = y + e[1], pz = z + e[2];
                        const int which = ((px >> 3) << 2) | ((py >> 3) << 1) | (pz >> 3);
                        if (neighbours[which] == kNoLeaf) {
                            throw std::logic_error("marchingCubes: crossed edge without owner");
                        }
                        const OwnerLeaf& owner = leaves[neighbours[which]];
                        idx[c] = static_cast<std::uint32_t>(
                            owner.firstVertex + owner.localVertex(e[3], px & 7, py & 7, pz & 7));
                    }
                    if (ctx.flipWinding)
                        std::swap(idx[1], idx[2]);
                    mesh.triangles[tri++] = {idx[0], idx[1], idx[2]};
                }
            }
        }
    }
}

bool isLevelSet(const openvdb::FloatGrid& grid) {
    return grid.getGridClass() == openvdb::GRID_LEVEL_SET;
}

} // namespace

MarchingCubesSettings settingsFor(const openvdb::FloatGrid& grid, float isoValue) {
    MarchingCubesSettings s;
    s.isoValue = isoValue;
    s.levelSet = isLevelSet(grid);
    return s;
}

TriangleMesh marchingCubes(const openvdb::FloatGrid& input, const MarchingCubesSettings& settings) {
    if (!std::isfinite(settings.isoValue) || (!settings.levelSet && settings.isoValue <= 0.0f)) {
        throw SettingsError("", "iso value " + std::to_string(settings.isoValue) +
                                    (settings.levelSet ? " is not finite"
                                                       : " must be > 0 for a fog volume (inactive "
                                                         "voxels count as 0)"));
    }
    const float iso = settings.levelSet ? -settings.isoValue : settings.isoValue;

    // Active tiles hold fluid too: mesh them voxel by voxel (a copy only if there are any).
    const openvdb::FloatGrid* grid = &input;
    openvdb::FloatGrid::Ptr voxelized;
    if (input.tree().hasActiveTiles()) {
        voxelized = input.deepCopy();
        voxelized->tree().voxelizeActiveTiles();
        grid = voxelized.get();
    }

    // Classify the grid's leaves: any inside voxel, and all 512 voxels inside.
    std::vector<const LeafT*> gridLeaves;
    gridLeaves.reserve(grid->tree().leafCount());
    for (auto it = grid->tree().cbeginLeaf(); it; ++it)
        gridLeaves.push_back(it.getLeaf());
    std::sort(gridLeaves.begin(), gridLeaves.end(),
              [](const LeafT* a, const LeafT* b) { return a->origin() < b->origin(); });
    std::vector<std::uint8_t> leafState(gridLeaves.size()); // bit 0: any inside, bit 1: all
    const float sign = settings.levelSet ? -1.0f : 1.0f;
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, gridLeaves.size(), 16),
        [&](const tbb::blocked_range<std::size_t>& r) {
            for (std::size_t i = r.begin(); i != r.end(); ++i) {
                const LeafT& leaf = *gridLeaves[i];
                const float* data = leaf.buffer().data();
                const bool allActive = leaf.getValueMask().isOn();
                int inside = 0;
                for (openvdb::Index n = 0; n < LeafT::SIZE; ++n) {
                    const bool used = settings.levelSet || leaf.isValueOn(n);
                    inside += (used && sign * data[n] > iso) ? 1 : 0;
                }
                leafState[i] = std::uint8_t(
                    (inside > 0 ? 1 : 0) |
                    (inside == int(LeafT::SIZE) && (allActive || settings.levelSet) ? 2 : 0));
            }
        });
    const openvdb::FloatTree& tree = grid->tree();
    auto stateAt = [&](const Coord& origin) -> int {
        const auto it =
            std::lower_bound(gridLeaves.begin(), gridLeaves.end(), origin,
                             [](const LeafT* leaf, const Coord& o) { return leaf->origin() < o; });
        if (it != gridLeaves.end() && (*it)->origin() == origin) {
            return leafState[std::size_t(it - gridLeaves.begin())];
        }
        // A tile: inactive (0) for a fog volume; a level set's tiles keep their sign.
        return (settings.levelSet && sign * tree.getValue(origin) > iso) ? 3 : 0;
    };

    // Owner leaves: every leaf and its neighbours below in x, y, z, since a cell whose
    // minimum corner lies there may have a corner in the leaf. Keep those whose cells can be
    // crossed: the eight leaves holding their corners are neither all outside nor all inside.
    std::vector<Coord> candidates;
    candidates.reserve(gridLeaves.size() * 8);
    for (const LeafT* leaf : gridLeaves) {
        const Coord o = leaf->origin();
        for (int d = 0; d < 8; ++d) {
            candidates.push_back(
                o.offsetBy(-kDim * ((d >> 2) & 1), -kDim * ((d >> 1) & 1), -kDim * (d & 1)));
        }
    }
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
    std::vector<std::uint8_t> keep(candidates.size());
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, candidates.size(), 64),
        [&](const tbb::blocked_range<std::size_t>& r) {
            for (std::size_t c = r.begin(); c != r.end(); ++c) {
                int any = 0, all = 2;
                for (int d = 0; d < 8; ++d) {
                    const int st = stateAt(candidates[c].offsetBy(
                        kDim * ((d >> 2) & 1), kDim * ((d >> 1) & 1), kDim * (d & 1)));
                    any |= st & 1;
                    all &= st & 2;
                }
                keep[c] = (any && !all) ? 1 : 0;
            }
        });
    std::vector<Coord> origins;
    origins.reserve(candidates.size());
    for (std::size_t c = 0; c < candidates.size(); ++c) {
        if (keep[c])
            origins.push_back(candidates[c]);
    }

    std::vector<OwnerLeaf> leaves(origins.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, leaves.size(), 8),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                          BlockReader reader(*grid, settings);
                          std::vector<float> block(kBlock * kBlock * kBlock);
                          for (std::size_t i = r.begin(); i != r.end(); ++i) {
                              leaves[i].origin = origins[i];
                              reader.read(origins[i], block.data());
                              countLeaf(leaves[i], block.data(), iso);
                          }
                      });

    std::size_t vertexCount = 0, triangleCount = 0;
    for (OwnerLeaf& leaf : leaves) {
        leaf.firstVertex = vertexCount;
        leaf.firstTriangle = triangleCount;
        vertexCount += leaf.vertexCount;
        triangleCount += leaf.triangleCount;
    }
    if (vertexCount > std::numeric_limits<std::uint32_t>::max()) {
        throw SettingsError("", "mesh too large: " + std::to_string(vertexCount) + " vertices");
    }

    TriangleMesh mesh;
    mesh.points.resize(vertexCount);
    mesh.normals.resize(vertexCount);
    mesh.triangles.resize(triangleCount);

    // A map whose Jacobian flips handedness would turn the triangles inside out.
    const IndexToWorld map(*grid->transform().baseMap());
    MeshContext ctx{&map, iso, map.mirrors(), &leaves, &mesh};

    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, leaves.size(), 8),
        [&](const tbb::blocked_range<std::size_t>& r) {
            BlockReader reader(*grid, settings);
            std::vector<float> block(kBlock * kBlock * kBlock);
            for (std::size_t i = r.begin(); i != r.end(); ++i) {
                const OwnerLeaf& leaf = leaves[i];
                if (leaf.vertexCount == 0 && leaf.triangleCount == 0)
                    continue;
                std::size_t neighbours[8];
                for (int d = 0; d < 8; ++d) {
                    const Coord o = leaf.origin.offsetBy(kDim * ((d >> 2) & 1),
                                                         kDim * ((d >> 1) & 1), kDim * (d & 1));
                    const auto it = std::lower_bound(origins.begin(), origins.end(), o);
                    // A neighbour that is not an owner leaf owns no crossed edge.
                    neighbours[d] = (it != origins.end() && *it == o)
                                        ? static_cast<std::size_t>(it - origins.begin())
                                        : kNoLeaf;
                }
                reader.read(leaf.origin, block.data());
                meshLeaf(i, neighbours, block.data(), ctx);
            }
        });
    return mesh;
}

} // namespace sph::surfacing
