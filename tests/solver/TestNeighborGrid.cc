// Tests of the uniform-grid neighbour search (solver/NeighborGrid.h): the sort is a stable
// permutation by cell, and after reordering, buildLists gives exactly the brute-force
// neighbours of every query, in increasing index order, also for points outside the grid's
// domain (clamped into the border cells) and for queries that are not points.

#include "solver/NeighborGrid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

using namespace sph;

namespace {

std::vector<Vec3> randomPoints(std::size_t n, const Box& box, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::vector<Vec3> out(n);
    for (Vec3& p : out)
        for (int a = 0; a < 3; ++a)
            p[a] = std::uniform_real_distribution<float>(box.min[a], box.max[a])(rng);
    return out;
}

std::vector<std::uint32_t> listOf(const NeighborLists& lists, std::size_t i) {
    return {lists.data(i), lists.data(i) + lists.count(i)};
}

/// Sorts `points` with `grid`, checks the permutation, returns the reordered points.
std::vector<Vec3> sortAndReorder(NeighborGrid& grid, const std::vector<Vec3>& points) {
    std::vector<std::uint32_t> order;
    grid.sort(points, order);
    EXPECT_EQ(order.size(), points.size());
    std::vector<std::uint32_t> seen(order);
    std::sort(seen.begin(), seen.end());
    for (std::size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i], i) << "not a permutation";
    std::vector<Vec3> sorted(points.size());
    for (std::size_t i = 0; i < order.size(); ++i) sorted[i] = points[order[i]];
    return sorted;
}

void expectListsEqualBruteForce(const NeighborGrid& grid, const std::vector<Vec3>& queries,
                                const std::vector<Vec3>& sorted, float radius) {
    NeighborLists lists;
    grid.buildLists(queries, sorted, radius, lists);
    ASSERT_EQ(lists.size(), queries.size());
    std::size_t pairs = 0;
    for (std::size_t i = 0; i < queries.size(); ++i) {
        const std::vector<std::uint32_t> got = listOf(lists, i);
        const std::vector<std::uint32_t> want = NeighborGrid::bruteForce(queries[i], sorted, radius);
        // bruteForce is in index order, so equal vectors = equal sets in increasing order.
        EXPECT_TRUE(std::is_sorted(got.begin(), got.end())) << "query " << i;
        EXPECT_EQ(got, want) << "query " << i;
        pairs += want.size();
    }
    EXPECT_EQ(lists.pairs(), pairs);
}

} // namespace

TEST(NeighborGrid, CellCount) {
    // 1 x 0.5 x 0.25 with cells of 0.1: 10 x 5 x 3 (0.25 / 0.1 rounds up).
    EXPECT_EQ(NeighborGrid(Box{Vec3(0, 0, 0), Vec3(1, 0.5f, 0.25f)}, 0.1f).cellCount(), 150u);
    // Exact multiples: 4 x 2 x 2.
    EXPECT_EQ(NeighborGrid(Box{Vec3(-1, -1, -1), Vec3(1, 0, 0)}, 0.5f).cellCount(), 16u);
    // A flat or inverted domain still has one cell per axis.
    EXPECT_EQ(NeighborGrid(Box{Vec3(0, 0, 0), Vec3(0, 0, 0)}, 0.1f).cellCount(), 1u);
    EXPECT_EQ(NeighborGrid(Box{Vec3(1, 1, 1), Vec3(0, 0, 0)}, 0.1f).cellCount(), 1u);
    EXPECT_THROW(NeighborGrid(Box{Vec3(0, 0, 0), Vec3(1, 1, 1)}, 0.0f), std::invalid_argument);
    EXPECT_THROW(NeighborGrid(Box{Vec3(0, 0, 0), Vec3(1, 1, 1)}, -1.0f), std::invalid_argument);
    EXPECT_THROW(NeighborGrid(Box{Vec3(0, 0, 0), Vec3(1000, 1000, 1000)}, 0.001f),
                 std::length_error);
}

TEST(NeighborGrid, SortIsStableByCell) {
    // Cells of size 1 over [0, 3) x [0, 1) x [0, 1): cell = floor(x). Points outside are
    // clamped into the first and last cells.
    NeighborGrid grid(Box{Vec3(0, 0, 0), Vec3(3, 1, 1)}, 1.0f);
    ASSERT_EQ(grid.cellCount(), 3u);
    const std::vector<Vec3> points = {Vec3(2.5f, 0.5f, 0.5f), Vec3(0.2f, 0.5f, 0.5f),
                                      Vec3(1.5f, 0.5f, 0.5f), Vec3(-4.0f, 0.5f, 0.5f),
                                      Vec3(9.0f, 0.5f, 0.5f), Vec3(0.7f, 0.1f, 0.9f)};
    std::vector<std::uint32_t> order;
    grid.sort(points, order);
    // cell 0: points 1, 3, 5 (in input order); cell 1: 2; cell 2: 0, 4.
    EXPECT_EQ(order, (std::vector<std::uint32_t>{1, 3, 5, 2, 0, 4}));
}

TEST(NeighborGrid, NonFiniteAndHugePositionsGoToBorderCells) {
    // A blown-up simulation sorts NaN and huge positions before its stability check sees
    // them: they are clamped into the border cells (no undefined int conversion).
    NeighborGrid grid(Box{Vec3(0, 0, 0), Vec3(3, 1, 1)}, 1.0f);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    const std::vector<Vec3> points = {Vec3(1.5f, 0.5f, 0.5f), Vec3(nan, 0.5f, 0.5f),
                                      Vec3(3e38f, 0.5f, 0.5f), Vec3(-inf, 0.5f, 0.5f),
                                      Vec3(inf, nan, -3e38f)};
    std::vector<std::uint32_t> order;
    grid.sort(points, order);
    // cell 0: points 1 (NaN), 3 (-inf); cell 1: 0; cell 2: 2 (huge), 4 (inf).
    EXPECT_EQ(order, (std::vector<std::uint32_t>{1, 3, 0, 2, 4}));
}

TEST(NeighborGrid, ListsEqualBruteForce) {
    const Box domain{Vec3(0, 0, 0), Vec3(1.0f, 0.6f, 0.4f)};
    const float h = 0.1f;
    // Points in a box a bit larger than the domain: some are clamped into border cells.
    const Box spread{Vec3(-0.15f, -0.2f, -0.1f), Vec3(1.2f, 0.75f, 0.5f)};
    std::vector<Vec3> points = randomPoints(3000, spread, 12345u);
    // Plus a few far outside, and exact duplicates.
    points.push_back(Vec3(-5, 0.3f, 0.2f));
    points.push_back(Vec3(-5.05f, 0.3f, 0.2f));
    points.push_back(Vec3(0.5f, 40, -7));
    points.push_back(points[17]);
    points.push_back(points[17]);
    NeighborGrid grid(domain, h);
    const std::vector<Vec3> sorted = sortAndReorder(grid, points);
    // Queries = the points themselves (each finds itself), with radius h and smaller.
    expectListsEqualBruteForce(grid, sorted, sorted, h);
    expectListsEqualBruteForce(grid, sorted, sorted, 0.5f * h);
    // Other queries, also outside the domain.
    expectListsEqualBruteForce(grid, randomPoints(500, spread, 777u), sorted, h);
    NeighborLists lists;
    grid.buildLists(sorted, sorted, h, lists);
    for (std::size_t i = 0; i < sorted.size(); ++i) {
        const std::vector<std::uint32_t> l = listOf(lists, i);
        EXPECT_TRUE(std::binary_search(l.begin(), l.end(), std::uint32_t(i))) << i;
    }
    // The far-away pair finds each other and nothing else.
    const auto far = std::find_if(sorted.begin(), sorted.end(),
                                  [](const Vec3& p) { return p.x() == -5.0f; });
    ASSERT_NE(far, sorted.end());
    EXPECT_EQ(lists.count(std::size_t(far - sorted.begin())), 2u);
}

TEST(NeighborGrid, ListsEqualBruteForceAfterResort) {
    // The grid is re-sorted every sub-step: sort the reordered points again after moving them.
    const Box domain{Vec3(-0.5f, -0.5f, -0.5f), Vec3(0.5f, 0.5f, 0.5f)};
    NeighborGrid grid(domain, 0.08f);
    std::vector<Vec3> points = sortAndReorder(grid, randomPoints(2000, domain, 99u));
    const std::vector<Vec3> shift = randomPoints(points.size(), Box{Vec3::Constant(-0.05f),
                                                                    Vec3::Constant(0.05f)}, 5u);
    for (std::size_t i = 0; i < points.size(); ++i) points[i] += shift[i];
    const std::vector<Vec3> sorted = sortAndReorder(grid, points);
    expectListsEqualBruteForce(grid, sorted, sorted, 0.08f);
}

TEST(NeighborGrid, EmptyInput) {
    NeighborGrid grid(Box{Vec3(0, 0, 0), Vec3(1, 1, 1)}, 0.1f);
    std::vector<std::uint32_t> order{7, 8};
    grid.sort({}, order);
    EXPECT_TRUE(order.empty());
    NeighborLists lists;
    grid.buildLists({}, {}, 0.1f, lists);
    EXPECT_EQ(lists.size(), 0u);
    EXPECT_EQ(lists.pairs(), 0u);
    // Queries against no points: every list is empty.
    grid.buildLists(randomPoints(300, Box{Vec3(0, 0, 0), Vec3(1, 1, 1)}, 3u), {}, 0.1f, lists);
    ASSERT_EQ(lists.size(), 300u);
    for (std::size_t i = 0; i < lists.size(); ++i) EXPECT_EQ(lists.count(i), 0u);
    EXPECT_EQ(lists.pairs(), 0u);
    // Reusing lists for fewer queries shrinks them.
    grid.buildLists({Vec3(0.5f, 0.5f, 0.5f)}, {}, 0.1f, lists);
    EXPECT_EQ(lists.size(), 1u);
    EXPECT_TRUE(NeighborGrid::bruteForce(Vec3(0, 0, 0), {}, 1.0f).empty());
}

TEST(NeighborGrid, HandBuiltNeighbours) {
    // Four points on a line, 0.06 apart, radius 0.1: each sees itself and its direct
    // neighbours only (0.12 > 0.1). Strict inequality: a point exactly at the radius is out.
    NeighborGrid grid(Box{Vec3(0, 0, 0), Vec3(1, 1, 1)}, 0.1f);
    const std::vector<Vec3> points = {Vec3(0.10f, 0.5f, 0.5f), Vec3(0.16f, 0.5f, 0.5f),
                                      Vec3(0.22f, 0.5f, 0.5f), Vec3(0.28f, 0.5f, 0.5f),
                                      Vec3(0.5f, 0.5f, 0.5f), Vec3(0.5f, 0.5f, 0.75f)};
    const std::vector<Vec3> sorted = sortAndReorder(grid, points);
    NeighborLists lists;
    grid.buildLists(sorted, sorted, 0.1f, lists);
    std::vector<std::size_t> counts;
    for (std::size_t i = 0; i < sorted.size(); ++i) counts.push_back(lists.count(i));
    std::vector<std::size_t> want(sorted.size());
    for (std::size_t i = 0; i < sorted.size(); ++i) {
        const float x = sorted[i].x();
        want[i] = x > 0.4f ? 1 : (x < 0.12f || x > 0.26f ? 2 : 3);
    }
    EXPECT_EQ(counts, want);
    // Radius 0.25 exactly: the two points 0.25 apart in z do not see each other.
    const std::vector<Vec3> two = {Vec3(0.5f, 0.5f, 0.5f), Vec3(0.5f, 0.5f, 0.75f)};
    NeighborGrid coarse(Box{Vec3(0, 0, 0), Vec3(1, 1, 1)}, 0.25f);
    const std::vector<Vec3> s2 = sortAndReorder(coarse, two);
    coarse.buildLists(s2, s2, 0.25f, lists);
    EXPECT_EQ(lists.count(0), 1u);
    EXPECT_EQ(lists.count(1), 1u);
}

TEST(NeighborGrid, LatticeTiesAndSymmetry) {
    // The initial fluid is a lattice of spacing h / 2: many pairs sit at exactly h (in real
    // numbers). Whatever rounding decides for them, the relation must be symmetric (pair
    // forces need both sides) and agree with the brute-force reference.
    const float d = 0.02f, h = 2.0f * d;
    std::vector<Vec3> points;
    for (int k = 0; k < 8; ++k)
        for (int j = 0; j < 8; ++j)
            for (int i = 0; i < 8; ++i)
                points.push_back(Vec3(0.1f, 0.2f, 0.3f) + d * Vec3(i + 0.5f, j + 0.5f, k + 0.5f));
    NeighborGrid grid(Box{Vec3(0.06f, 0.14f, 0.22f), Vec3(0.5f, 0.5f, 0.5f)}, h);
    const std::vector<Vec3> sorted = sortAndReorder(grid, points);
    expectListsEqualBruteForce(grid, sorted, sorted, h);
    NeighborLists lists;
    grid.buildLists(sorted, sorted, h, lists);
    for (std::size_t i = 0; i < sorted.size(); ++i)
        for (std::uint32_t c = 0; c < lists.count(i); ++c) {
            const std::uint32_t j = lists.data(i)[c];
            const std::vector<std::uint32_t> back = listOf(lists, j);
            EXPECT_TRUE(std::binary_search(back.begin(), back.end(), std::uint32_t(i)))
                << i << " sees " << j << " but not the other way round";
        }
    // An interior particle sees the 27 lattice points with |n|^2 < 4 (1 + 6 + 12 + 8), plus
    // those of the 6 at exactly 2 d that rounding puts inside.
    const Vec3 inner = Vec3(0.1f, 0.2f, 0.3f) + d * Vec3(4.5f, 4.5f, 4.5f);
    const auto it = std::find(sorted.begin(), sorted.end(), inner);
    ASSERT_NE(it, sorted.end());
    const std::size_t count = lists.count(std::size_t(it - sorted.begin()));
    EXPECT_GE(count, 27u);
    EXPECT_LE(count, 33u);
}

TEST(NeighborGrid, PairJustInsideRadiusAcrossTwoCellBoundaries) {
    // Two points 0.04 - 4e-9 apart in x (in float: |d|^2 = 0.00159999961 < 0.04^2), with
    // cells of 0.04 from x = -0.08 (the grid domain of a container at 0 with a margin). In
    // float, (0.0799999908 - -0.08) rounds to exactly 0.16, so the second point lands in cell
    // 4 while the first is in cell 2 (0.11999999 * 25 = 2.9999998): a query scans cells 1 to 3
    // and misses a neighbour that bruteForce finds. (Physically harmless, W(h - 1e-7 h) ~ 0,
    // but the lists are no longer the points closer than the radius.)
    const float h = 0.04f;
    NeighborGrid grid(Box{Vec3(-0.08f, 0.0f, 0.0f), Vec3(1, 1, 1)}, h);
    const std::vector<Vec3> points = {Vec3(0x1.47ae12p-5f, 0.5f, 0.5f),
                                      Vec3(0x1.47ae12p-4f, 0.5f, 0.5f)};
    ASSERT_LT((points[1] - points[0]).squaredNorm(), h * h);
    const std::vector<Vec3> sorted = sortAndReorder(grid, points);
    expectListsEqualBruteForce(grid, sorted, sorted, h);
}

TEST(NeighborGrid, ListsEqualBruteForceNearCellBoundaries) {
    // Points within a few ulps of cell boundaries, with a domain origin and cell sizes that
    // are not exact in binary: the rounding of the cell index must not lose pairs closer
    // than the radius (fixed seeds).
    std::mt19937 rng(1u);
    for (int trial = 0; trial < 60; ++trial) {
        const float h = std::uniform_real_distribution<float>(0.01f, 0.2f)(rng);
        const Vec3 o(std::uniform_real_distribution<float>(-3, 3)(rng),
                     std::uniform_real_distribution<float>(-3, 3)(rng), -0.08f);
        NeighborGrid grid(Box{o, o + Vec3::Constant(10 * h)}, h);
        std::vector<Vec3> points;
        for (int n = 0; n < 300; ++n) {
            Vec3 p;
            for (int a = 0; a < 3; ++a) {
                float v = o[a] + float(rng() % 10) * h;
                const int ulps = int(rng() % 9) - 4;
                for (int u = 0; u < std::abs(ulps); ++u)
                    v = std::nextafter(v, ulps > 0 ? 1e9f : -1e9f);
                p[a] = v;
            }
            points.push_back(p);
        }
        const std::vector<Vec3> sorted = sortAndReorder(grid, points);
        expectListsEqualBruteForce(grid, sorted, sorted, h);
        if (HasFailure()) {
            ADD_FAILURE() << "trial " << trial << ", h = " << h << ", origin " << o.transpose();
            break;
        }
    }
}

TEST(NeighborGrid, EverySlabAxisGivesTheBruteForceLists) {
    // The slab axis is the slowest of the cell index (Slabs.h splits the fluid across it);
    // rows run along the lowest other axis. The lists stay exact for each choice.
    const Box box{Vec3(-0.3f, 0.0f, 0.1f), Vec3(0.5f, 0.35f, 0.4f)};
    const std::vector<Vec3> points = randomPoints(3000, box, 11);
    for (int axis = 0; axis < 3; ++axis) {
        NeighborGrid grid(box, 0.05f, axis);
        EXPECT_EQ(grid.slabAxis(), axis);
        const std::vector<Vec3> sorted = sortAndReorder(grid, points);
        expectListsEqualBruteForce(grid, sorted, sorted, 0.05f);
        // Layer by layer across the axis: each layer's points are one range, in order.
        ASSERT_EQ(grid.layerBegin(0), 0u);
        ASSERT_EQ(grid.layerBegin(grid.layers()), points.size());
        for (int l = 0; l < grid.layers(); ++l)
            for (std::uint32_t i = grid.layerBegin(l); i < grid.layerBegin(l + 1); ++i)
                ASSERT_EQ(grid.layerOf(sorted[i]), l) << "axis " << axis << " point " << i;
    }
    EXPECT_THROW(NeighborGrid(box, 0.05f, 3), std::invalid_argument);
}

TEST(NeighborGrid, KeysOrderEachCellWhateverTheInputOrder) {
    // Sorted with keys (particle ids), the order is a function of the set of points alone:
    // any input order gives the same sorted points, within a cell by increasing key.
    const Box box{Vec3(0, 0, 0), Vec3(1, 1, 1)};
    const std::vector<Vec3> points = randomPoints(2000, box, 5);
    std::vector<std::uint32_t> keys(points.size());
    for (std::size_t i = 0; i < keys.size(); ++i) keys[i] = static_cast<std::uint32_t>(i * 7919 % 2000);
    NeighborGrid grid(box, 0.1f, 1);
    std::vector<std::uint32_t> order;
    grid.sort(points, order, &keys);
    std::vector<std::uint32_t> sortedKeys;
    for (std::uint32_t i : order) sortedKeys.push_back(keys[i]);
    // A shuffled copy of the same points and keys sorts to the same key sequence.
    std::vector<std::size_t> shuffle(points.size());
    for (std::size_t i = 0; i < shuffle.size(); ++i) shuffle[i] = i;
    std::shuffle(shuffle.begin(), shuffle.end(), std::mt19937(3));
    std::vector<Vec3> points2;
    std::vector<std::uint32_t> keys2;
    for (std::size_t i : shuffle) {
        points2.push_back(points[i]);
        keys2.push_back(keys[i]);
    }
    std::vector<std::uint32_t> order2;
    grid.sort(points2, order2, &keys2);
    std::vector<std::uint32_t> sortedKeys2;
    for (std::uint32_t i : order2) sortedKeys2.push_back(keys2[i]);
    EXPECT_EQ(sortedKeys, sortedKeys2);
}

TEST(NeighborGrid, ListsForARangeOfQueriesOnly) {
    const Box box{Vec3(0, 0, 0), Vec3(1, 1, 1)};
    NeighborGrid grid(box, 0.1f);
    const std::vector<Vec3> sorted = sortAndReorder(grid, randomPoints(1500, box, 9));
    NeighborLists all, some;
    grid.buildLists(sorted, sorted, 0.1f, all);
    grid.buildLists(sorted, sorted, 0.1f, some, 300, 900);
    for (std::size_t i = 0; i < sorted.size(); ++i) {
        if (i >= 300 && i < 900)
            EXPECT_EQ(listOf(some, i), listOf(all, i)) << i;
        else
            EXPECT_EQ(some.count(i), 0u) << i;
    }
}
