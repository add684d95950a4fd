#pragma once
/// @file NeighborGrid.h
/// Uniform-grid neighbour search (seed section 4.1.3): cells of size h over a fixed domain,
/// particles sorted by cell with a counting sort (O(n)), and per-particle neighbour lists
/// built in parallel. Cell index is x-fastest, so the three cells of a row in x are one
/// contiguous range of sorted particles: a query scans 9 ranges instead of 27 cells.
/// Everything is deterministic: lists hold neighbours in sorted-index order whatever the
/// number of threads.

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
    /// into the border cells (still found, only less efficiently).
    NeighborGrid(const Box& domain, float cellSize);

    /// Sorts `points` by cell: fills `order` with the permutation (new index -> old index)
    /// and remembers the cell ranges for that sorted order. The caller reorders its arrays.
    void sort(const std::vector<Vec3>& points, std::vector<std::uint32_t>& order);

    /// For each of `queries`, the indices of the sorted points (as passed to the last
    /// sort(), after reordering) closer than `radius`, including itself if it is one.
    void buildLists(const std::vector<Vec3>& queries, const std::vector<Vec3>& sortedPoints,
                    float radius, NeighborLists& lists) const;

    /// Brute-force reference used by the tests: all points with |q - p| < radius.
    static std::vector<std::uint32_t> bruteForce(const Vec3& q, const std::vector<Vec3>& points,
                                                 float radius);

    std::size_t cellCount() const { return mCellStart.size() - 1; }

private:
    std::uint32_t cellOf(const Vec3& x) const;
    int clampCoord(float v, int axis) const;

    Vec3 mOrigin;
    float mInvCell;
    int mDims[3];
    std::vector<std::uint32_t> mCellStart; ///< size cells + 1
    std::vector<std::uint32_t> mCellOfPoint;
};

} // namespace sph
