#include "NeighborGrid.h"

#if defined(__AVX512F__)
#include <immintrin.h>
#endif
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace sph {

std::size_t NeighborLists::pairs() const {
    std::size_t total = 0;
    for (std::uint32_t c : mCount) total += c;
    return total;
}

NeighborGrid::NeighborGrid(const Box& domain, float cellSize, int slabAxis)
    // Cells 1e-6 larger than asked, and cell coordinates in double (clampCoord): then two
    // points whose float distance is below cellSize are never two cells apart after rounding
    // (test NeighborGrid.PairJustInsideRadiusAcrossTwoCellBoundaries).
    : mOrigin(domain.min), mInvCell(static_cast<float>(1.0 / (double(cellSize) * (1.0 + 1e-6)))) {
    if (!(cellSize > 0.0f)) throw std::invalid_argument("NeighborGrid: cell size must be > 0");
    if (slabAxis < 0 || slabAxis > 2) throw std::invalid_argument("NeighborGrid: no axis " +
                                                                  std::to_string(slabAxis));
    for (int a = 0, k = 0; a < 3; ++a)
        if (a != slabAxis) mAxis[k++] = a;
    mAxis[2] = slabAxis;
    double cells = 1;
    for (int a = 0; a < 3; ++a) {
        const float extent = std::max(domain.max[a] - domain.min[a], cellSize);
        mDims[a] = std::max(1, static_cast<int>(std::ceil(extent * mInvCell)));
        cells *= mDims[a];
    }
    if (cells > 4.0e8) throw std::length_error("NeighborGrid: domain too large for its cell size");
    mCellStart.assign(static_cast<std::size_t>(cells) + 1, 0);
}

int NeighborGrid::clampCoord(float v, int axis) const {
    // Clamp before the cast: casting a NaN or out-of-range value to int is undefined.
    const double c = std::floor((double(v) - mOrigin[axis]) * double(mInvCell));
    if (!(c > 0.0)) return 0; // also NaN
    return c < double(mDims[axis] - 1) ? static_cast<int>(c) : mDims[axis] - 1;
}

std::uint32_t NeighborGrid::cellOf(const Vec3& x) const {
    const int a0 = mAxis[0], a1 = mAxis[1], a2 = mAxis[2];
    const int c0 = clampCoord(x[a0], a0), c1 = clampCoord(x[a1], a1), c2 = clampCoord(x[a2], a2);
    return static_cast<std::uint32_t>((c2 * mDims[a1] + c1) * mDims[a0] + c0);
}

void NeighborGrid::sort(const std::vector<Vec3>& points, std::vector<std::uint32_t>& order,
                        const std::vector<std::uint32_t>* keys) {
    const std::size_t n = points.size();
    mCellOfPoint.resize(n);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                          for (std::size_t i = r.begin(); i != r.end(); ++i)
                              mCellOfPoint[i] = cellOf(points[i]);
                      });
    // Counting sort: stable, so equal cells keep their previous relative order.
    std::fill(mCellStart.begin(), mCellStart.end(), 0u);
    for (std::size_t i = 0; i < n; ++i) ++mCellStart[mCellOfPoint[i] + 1];
    for (std::size_t c = 1; c < mCellStart.size(); ++c) mCellStart[c] += mCellStart[c - 1];
    order.resize(n);
    std::vector<std::uint32_t> cursor(mCellStart.begin(), mCellStart.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
        order[cursor[mCellOfPoint[i]]++] = static_cast<std::uint32_t>(i);
    if (!keys)
        return;
    // Each cell's few points by key (insertion sort: a cell holds about 8, usually in order
    // already from the last sort).
    const std::vector<std::uint32_t>& key = *keys;
    const std::size_t cells = mCellStart.size() - 1;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, cells, 4096),
                      [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t c = r.begin(); c != r.end(); ++c) {
            std::uint32_t* begin = order.data() + mCellStart[c];
            std::uint32_t* end = order.data() + mCellStart[c + 1];
            for (std::uint32_t* i = begin + (begin != end); i < end; ++i) {
                const std::uint32_t moving = *i;
                std::uint32_t* j = i;
                for (; j > begin && key[*(j - 1)] > key[moving]; --j)
                    *j = *(j - 1);
                *j = moving;
            }
        }
    });
}

namespace {

/// Candidate points of one cell's 27-cell neighbourhood, as structure of arrays so that the
/// distance test below vectorises.
struct Candidates {
    std::vector<float> x, y, z;
    std::vector<std::uint32_t> index;
    std::size_t size = 0;
    void reserve(std::size_t n) {
        if (x.size() >= n) return;
        x.resize(n);
        y.resize(n);
        z.resize(n);
        index.resize(n);
    }
};

/// Writes, in order, the indices of the candidates closer than sqrt(r2) to q; returns how
/// many. `out` must have room for candidates.size + 16 entries. With AVX-512 this is a
/// compress-store of 16 candidates at a time; the result is the same either way.
std::size_t selectWithin(const Vec3& q, const Candidates& cand, float r2, std::uint32_t* out) {
    const std::size_t m = cand.size;
    const float* px = cand.x.data();
    const float* py = cand.y.data();
    const float* pz = cand.z.data();
    const std::uint32_t* idx = cand.index.data();
    std::size_t k = 0, c = 0;
#if defined(__AVX512F__)
    const __m512 qx = _mm512_set1_ps(q[0]), qy = _mm512_set1_ps(q[1]), qz = _mm512_set1_ps(q[2]);
    const __m512 rr = _mm512_set1_ps(r2);
    for (; c < m; c += 16) {
        const __mmask16 valid =
            m - c >= 16 ? __mmask16(0xFFFF) : __mmask16((1u << (m - c)) - 1u);
        const __m512 dx = _mm512_sub_ps(_mm512_maskz_loadu_ps(valid, px + c), qx);
        const __m512 dy = _mm512_sub_ps(_mm512_maskz_loadu_ps(valid, py + c), qy);
        const __m512 dz = _mm512_sub_ps(_mm512_maskz_loadu_ps(valid, pz + c), qz);
        // The same rounding as the scalar path: (dx*dx + dy*dy) + dz*dz, no fused multiply-add.
        const __m512 d2 = _mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(dx, dx), _mm512_mul_ps(dy, dy)),
                                        _mm512_mul_ps(dz, dz));
        const __mmask16 hit = _mm512_mask_cmp_ps_mask(valid, d2, rr, _CMP_LT_OQ);
        const __m512i ids = _mm512_maskz_loadu_epi32(valid, idx + c);
        _mm512_mask_compressstoreu_epi32(out + k, hit, ids);
        k += static_cast<std::size_t>(__builtin_popcount(hit));
    }
#else
    for (; c < m; ++c) {
        const float dx = px[c] - q[0], dy = py[c] - q[1], dz = pz[c] - q[2];
        const float xy = dx * dx + dy * dy;
        const float dz2 = dz * dz;
        out[k] = idx[c];
        k += (xy + dz2) < r2;
    }
#endif
    return k;
}

} // namespace

void NeighborGrid::buildLists(const std::vector<Vec3>& queries,
                              const std::vector<Vec3>& sortedPoints, float radius,
                              NeighborLists& lists, std::size_t first, std::size_t last) const {
    const std::size_t n = queries.size();
    const std::size_t blocks = (n + NeighborLists::kBlock - 1) / NeighborLists::kBlock;
    lists.mBlocks.resize(blocks);
    lists.mBegin.resize(n);
    lists.mCount.resize(n);
    const float r2 = radius * radius;
    const int a0 = mAxis[0], a1 = mAxis[1], a2 = mAxis[2];
    const int nx = mDims[a0], ny = mDims[a1], nz = mDims[a2];
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks, 1),
                      [&](const tbb::blocked_range<std::size_t>& br) {
        Candidates cand;
        for (std::size_t b = br.begin(); b != br.end(); ++b) {
            // The block's storage only grows, so steady-state sub-steps allocate nothing.
            std::vector<std::uint32_t>& store = lists.mBlocks[b];
            std::size_t used = 0;
            const std::size_t end = std::min(n, (b + 1) * NeighborLists::kBlock);
            int lastCell[3] = {-1, -1, -1};
            for (std::size_t i = b * NeighborLists::kBlock; i < end; ++i) {
                if (i < first || i >= last) {
                    lists.mBegin[i] = static_cast<std::uint32_t>(used);
                    lists.mCount[i] = 0;
                    continue;
                }
                const Vec3 q = queries[i];
                // Cell coordinates along the fastest, middle and slowest axis.
                const int cx = clampCoord(q[a0], a0), cy = clampCoord(q[a1], a1),
                          cz = clampCoord(q[a2], a2);
                if (cx != lastCell[0] || cy != lastCell[1] || cz != lastCell[2]) {
                    // Gather the neighbourhood once for every run of queries in one cell
                    // (queries sorted by cell come in such runs).
                    lastCell[0] = cx, lastCell[1] = cy, lastCell[2] = cz;
                    const int x0 = std::max(cx - 1, 0), x1 = std::min(cx + 1, nx - 1);
                    cand.size = 0;
                    for (int z = std::max(cz - 1, 0); z <= std::min(cz + 1, nz - 1); ++z)
                        for (int y = std::max(cy - 1, 0); y <= std::min(cy + 1, ny - 1); ++y) {
                            const std::size_t row = (static_cast<std::size_t>(z) * ny + y) * nx;
                            const std::uint32_t jb = mCellStart[row + x0];
                            const std::uint32_t je = mCellStart[row + x1 + 1];
                            cand.reserve(cand.size + (je - jb));
                            for (std::uint32_t j = jb; j < je; ++j, ++cand.size) {
                                cand.x[cand.size] = sortedPoints[j][0];
                                cand.y[cand.size] = sortedPoints[j][1];
                                cand.z[cand.size] = sortedPoints[j][2];
                                cand.index[cand.size] = j;
                            }
                        }
                }
                const std::size_t m = cand.size;
                const std::size_t begin = used;
                if (store.size() < begin + m + 16) store.resize(2 * (begin + m + 16));
                const std::size_t k = selectWithin(q, cand, r2, store.data() + begin);
                used = begin + k;
                lists.mBegin[i] = static_cast<std::uint32_t>(begin);
                lists.mCount[i] = static_cast<std::uint32_t>(k);
            }
        }
    });
}

std::vector<std::uint32_t> NeighborGrid::bruteForce(const Vec3& q, const std::vector<Vec3>& points,
                                                    float radius) {
    std::vector<std::uint32_t> out;
    for (std::size_t j = 0; j < points.size(); ++j)
        if ((points[j] - q).squaredNorm() < radius * radius)
            out.push_back(static_cast<std::uint32_t>(j));
    return out;
}

} // namespace sph
