#pragma once
/// @file NeighborGrid.h
/// Uniform-grid neighbour search (seed section 4.1.3): cells of size h over a fixed domain,
/// particles sorted by cell with a counting sort (O(n)), and per-particle neighbour lists
/// built in parallel. The cell index runs fastest along one axis, so the three cells of a row
/// along it are one contiguous range of sorted particles: a query scans 9 ranges instead of
/// 27 cells. It runs slowest along the *slab axis*: a layer of cells across it (a slab) is one
/// contiguous range of sorted particles too, which is what splits the fluid among processes
/// (Slabs.h). By default the slab axis is z and rows run along x.
/// Everything is deterministic: lists hold neighbours in sorted-index order whatever the
/// number of threads; sorted with keys (the particle ids), the order within a cell is the
/// keys' and so depends on the set of points alone, not on the order they came in.

#include "Scene.h"

#include <cstdint>
#include <vector>

namespace sph {

/// Neighbour lists, stored in fixed blocks of particles so they can be filled in parallel
/// without a counting pass: the neighbours of particle i are
/// `data(i)[0 .. count(i))`.
class NeighborLists {
public:
    static constexpr std::size_t kBlock = 256;

    std::size_t size() const { return mCount.size(); }
    std::uint32_t count(std::size_t i) const { return mCount[i]; }
    const std::uint32_t* data(std::size_t i) const {
        return mBlocks[i / kBlock].data() + mBegin[i];
    }
    /// Total number of stored pairs.
    std::size_t pairs() const;

private:
    friend class NeighborGrid;
    std::vector<std::vector<std::uint32_t>> mBlocks;
    std::vector<std::uint32_t> mBegin;
    std::vector<std::uint32_t> mCount;
};

class NeighborGrid {
public:
    /// A grid of cells of size `cellSize` covering `domain`; points outside it are clamped
    /// into the border cells (still found, only less efficiently). `slabAxis` (0, 1, 2) is
    /// the slowest axis of the cell index; the other two follow in their order, the lower one
    /// fastest.
    NeighborGrid(const Box& domain, float cellSize, int slabAxis = 2);

    /// Sorts `points` by cell: fills `order` with the permutation (new index -> old index)
    /// and remembers the cell ranges for that sorted order. The caller reorders its arrays.
    /// Within a cell, points keep their previous relative order, or with @a keys (one per
    /// point, distinct) come in increasing key order.
    void sort(const std::vector<Vec3>& points, std::vector<std::uint32_t>& order,
              const std::vector<std::uint32_t>* keys = nullptr);

    /// For each of `queries`, the indices of the sorted points (as passed to the last
    /// sort(), after reordering) closer than `radius`, including itself if it is one.
    /// Only the queries [first, last) get lists (the others none), when given.
    void buildLists(const std::vector<Vec3>& queries, const std::vector<Vec3>& sortedPoints,
                    float radius, NeighborLists& lists, std::size_t first = 0,
                    std::size_t last = static_cast<std::size_t>(-1)) const;

    /// Brute-force reference used by the tests: all points with |q - p| < radius.
    static std::vector<std::uint32_t> bruteForce(const Vec3& q, const std::vector<Vec3>& points,
                                                 float radius);

    std::size_t cellCount() const { return mCellStart.size() - 1; }

    /// The slab axis, and the number of layers of cells across it.
    int slabAxis() const { return mAxis[2]; }
    int layers() const { return mDims[mAxis[2]]; }
    /// The layer of cells that holds @a x (clamped into the grid like every point).
    int layerOf(const Vec3& x) const { return clampCoord(x[mAxis[2]], mAxis[2]); }
    /// Where layer @a layer begins along the slab axis (m; layerOf() of a point at or above
    /// it and below the next layer's start is @a layer, up to rounding).
    double layerStart(int layer) const {
        return double(mOrigin[mAxis[2]]) + double(layer) / double(mInvCell);
    }
    /// The sorted points of layers [first, last) are [layerBegin(first), layerBegin(last)),
    /// for the last sort().
    std::uint32_t layerBegin(int layer) const {
        return mCellStart[static_cast<std::size_t>(layer) * mDims[mAxis[0]] * mDims[mAxis[1]]];
    }

private:
    std::uint32_t cellOf(const Vec3& x) const;
    int clampCoord(float v, int axis) const;

    Vec3 mOrigin;
    float mInvCell;
    int mDims[3];
    int mAxis[3]; ///< the axes from the fastest of the cell index to the slowest (the slab axis)
    std::vector<std::uint32_t> mCellStart; ///< size cells + 1
    std::vector<std::uint32_t> mCellOfPoint;
};

} // namespace sph
