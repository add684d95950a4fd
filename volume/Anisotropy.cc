/// @file Anisotropy.cc
/// Neighbourhoods from a sort by cell (cells of the neighbourhood radius, keyed like the
/// rasteriser's blocks), the 27 cells around each particle visited in key order, sums in
/// double, and Eigen's symmetric eigensolver for the covariance.

#include "volume/Anisotropy.h"

#include <Eigen/Eigenvalues>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <utility>

namespace sph::volume {

void validate(const AnisotropySettings& s) {
    auto fail = [](const char* name, double value, const char* what) {
        std::ostringstream msg;
        msg << "anisotropy settings: " << name << " = " << value << " " << what;
        throw RasterError(msg.str());
    };
    if (!(std::isfinite(s.radiusFactor) && s.radiusFactor > 0.0f && s.radiusFactor <= 4.0f))
        fail("radiusFactor", s.radiusFactor, "is not in (0, 4]");
    if (!(s.smoothing >= 0.0f && s.smoothing <= 1.0f))
        fail("smoothing", s.smoothing, "is not in [0, 1]");
    if (!(s.inflation >= -1.0f && s.inflation <= 0.0f))
        fail("inflation", s.inflation, "is not in [-1, 0]");
    if (!(std::isfinite(s.maxStretch) && s.maxStretch >= 1.0f))
        fail("maxStretch", s.maxStretch, "is not a finite number >= 1");
    if (s.minNeighbours < 0)
        fail("minNeighbours", s.minNeighbours, "is negative");
    if (!(s.isolatedScale > 0.0f && s.isolatedScale <= 1.0f))
        fail("isolatedScale", s.isolatedScale, "is not in (0, 1]");
}

namespace {

constexpr int kCellBits = 21;
constexpr std::int64_t kCellBias = std::int64_t(1) << (kCellBits - 1);
/// Cell indices must stay below this in magnitude (one cell of margin for the neighbours).
constexpr double kMaxCell = double(kCellBias - 2);

std::uint64_t cellKey(std::int64_t x, std::int64_t y, std::int64_t z) {
    return (std::uint64_t(x + kCellBias) << (2 * kCellBits)) |
           (std::uint64_t(y + kCellBias) << kCellBits) | std::uint64_t(z + kCellBias);
}

/// Writes particle i's ellipsoid from its neighbourhood's weighted mean and covariance.
void shape(std::size_t i, const Eigen::Vector3d& xi, const Eigen::Vector3d& mean,
           const Eigen::Matrix3d& cov, int neighbours, const AnisotropySettings& s,
           Ellipsoids& out, std::size_t& isolated) {
    const Eigen::Vector3d c = (1.0 - s.smoothing) * xi + double(s.smoothing) * mean;
    std::array<double, 3> a;
    Eigen::Matrix3d e = Eigen::Matrix3d::Identity();
    bool sphere = neighbours < s.minNeighbours;
    if (!sphere) {
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
        const Eigen::Vector3d ev = solver.eigenvalues(); // ascending
        const double s1 = ev(2);
        sphere = !(s1 > 0.0) || solver.info() != Eigen::Success;
        if (!sphere) {
            for (int k = 0; k < 3; ++k)
                a[std::size_t(k)] = std::max(ev(2 - k), s1 / double(s.maxStretch)) / s1;
            for (int k = 0; k < 3; ++k)
                e.col(k) = solver.eigenvectors().col(2 - k);
        }
    }
    if (sphere) {
        a.fill(double(s.isolatedScale));
        ++isolated;
    }
    Eigen::Matrix3d m = Eigen::Matrix3d::Zero(), inv = Eigen::Matrix3d::Zero();
    for (int k = 0; k < 3; ++k) {
        const double ak = a[std::size_t(k)];
        m += e.col(k) * e.col(k).transpose() / (ak * ak);
        inv += e.col(k) * e.col(k).transpose() * (ak * ak);
    }
    for (int k = 0; k < 3; ++k) {
        out.centres[3 * i + std::size_t(k)] = float(c(k));
        out.axes[3 * i + std::size_t(k)] = float(a[std::size_t(k)]);
        out.extent[3 * i + std::size_t(k)] = float(std::sqrt(inv(k, k)));
    }
    float* f = &out.form[6 * i];
    f[0] = float(m(0, 0));
    f[1] = float(m(1, 1));
    f[2] = float(m(2, 2));
    f[3] = float(m(0, 1));
    f[4] = float(m(0, 2));
    f[5] = float(m(1, 2));
}

/// The weights w = 1 - (r / radius)^3 of 16 candidates at (x, y, z) seen from xi, 0 for those
/// beyond the radius or at or past `valid`; also their offsets x_j - x_i. Restrict pointers
/// (and -fno-math-errno for sph_volume) let the compiler vectorise it.
void candidateWeights(const float* __restrict x, const float* __restrict y,
                      const float* __restrict z, const float* xi, std::uint32_t valid, float r2,
                      float invRadius, float* __restrict w, float* __restrict d0,
                      float* __restrict d1, float* __restrict d2) {
    const float x0 = xi[0], x1 = xi[1], x2 = xi[2];
    for (std::uint32_t l = 0; l < 16; ++l) {
        const float a = x[l] - x0, b = y[l] - x1, c = z[l] - x2;
        const float q2 = a * a + b * b + c * c;
        const float q = std::sqrt(q2) * invRadius;
        const bool in = q2 < r2 && l < valid;
        w[l] = in ? 1.0f - q * q * q : 0.0f;
        d0[l] = a;
        d1[l] = b;
        d2[l] = c;
    }
}

/// acc0 += w, acc1..3 += w (c_j - c_i) for 16 candidates with centres (x, y, z).
void accumulateCentres(const float* __restrict x, const float* __restrict y,
                       const float* __restrict z, const float* ci, const float* __restrict w,
                       float* __restrict acc0, float* __restrict acc1, float* __restrict acc2,
                       float* __restrict acc3) {
    const float c0 = ci[0], c1 = ci[1], c2 = ci[2];
    for (int l = 0; l < 16; ++l) {
        acc0[l] += w[l];
        acc1[l] += w[l] * (x[l] - c0);
        acc2[l] += w[l] * (y[l] - c1);
        acc3[l] += w[l] * (z[l] - c2);
    }
}

} // namespace

Ellipsoids computeEllipsoids(const ParticleView& view, float supportRadius,
                             const AnisotropySettings& s) {
    validate(s);
    if (!(std::isfinite(supportRadius) && supportRadius > 0.0f)) {
        std::ostringstream msg;
        msg << "anisotropy: supportRadius = " << supportRadius << " is not a finite positive number";
        throw RasterError(msg.str());
    }
    const std::size_t n = view.count;
    Ellipsoids out;
    out.centres.resize(3 * n);
    out.axes.resize(3 * n);
    out.form.resize(6 * n);
    out.extent.resize(3 * n);
    if (n == 0)
        return out;
    if (!view.positions)
        throw RasterError("particles: positions is null");

    // Cells of half the radius: the 5^3 cells around a particle's hold its neighbourhood.
    const double radius = double(s.radiusFactor) * double(supportRadius);
    const double cellSize = 0.5 * radius;
    const float r2 = float(radius * radius), invRadius = float(1.0 / radius);
    const float* p = view.positions;
    std::vector<std::pair<std::uint64_t, std::uint32_t>> order(n);
    std::vector<std::array<std::int64_t, 3>> cell(n);
    for (std::size_t i = 0; i < n; ++i) {
        for (int a = 0; a < 3; ++a) {
            const double t = double(p[3 * i + std::size_t(a)]) / cellSize;
            if (!(std::abs(t) < kMaxCell)) {
                std::ostringstream msg;
                msg << "particle " << i << ": position is not finite or lies more than "
                    << kMaxCell << " half neighbourhood radii (" << cellSize
                    << " m) from the origin";
                throw RasterError(msg.str());
            }
            cell[i][std::size_t(a)] = std::int64_t(std::floor(t));
        }
        order[i] = {cellKey(cell[i][0], cell[i][1], cell[i][2]), std::uint32_t(i)};
    }
    tbb::parallel_sort(order.begin(), order.end());
    std::vector<std::uint64_t> keys;
    std::vector<std::uint32_t> start;
    // Positions in sorted order, one array an axis, padded by a lane block so that the inner
    // loop reads whole blocks (padding lanes are masked off).
    constexpr std::size_t kLanes = 16;
    std::vector<float> sorted[3];
    for (auto& v : sorted)
        v.assign(n + kLanes, 0.0f);
    for (std::size_t k = 0; k < n; ++k) {
        if (k == 0 || order[k].first != order[k - 1].first) {
            keys.push_back(order[k].first);
            start.push_back(std::uint32_t(k));
        }
        for (int a = 0; a < 3; ++a)
            sorted[a][k] = p[3 * std::size_t(order[k].second) + std::size_t(a)];
    }
    start.push_back(std::uint32_t(n));

    // The sorted ranges [k0, k1) holding the candidates of the particles of cell c: the 5 x 5
    // columns of 5 cells around it (a column is contiguous in key order), in key order.
    struct Range {
        std::uint32_t k0, k1;
    };
    auto cellRanges = [&](std::size_t c, Range* ranges) {
        const std::array<std::int64_t, 3>& at = cell[order[start[c]].second];
        int count = 0;
        for (int dx = -2; dx <= 2; ++dx)
            for (int dy = -2; dy <= 2; ++dy) {
                const std::uint64_t lo = cellKey(at[0] + dx, at[1] + dy, at[2] - 2);
                const std::uint64_t hi = cellKey(at[0] + dx, at[1] + dy, at[2] + 2);
                const auto first = std::lower_bound(keys.begin(), keys.end(), lo);
                if (first == keys.end() || *first > hi)
                    continue;
                const auto last = std::upper_bound(first, keys.end(), hi);
                ranges[count++] = {start[std::size_t(first - keys.begin())],
                                   start[std::size_t(last - keys.begin())]};
            }
        return count;
    };
    // Calls f(i, forRanges) for every particle i, cell by cell in parallel (the ranges found
    // once a cell); forRanges(g) calls g(k0, k1) for each candidate range of i's cell.
    auto forEachParticle = [&](auto&& f) {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, keys.size(), 16),
                          [&](const tbb::blocked_range<std::size_t>& cells) {
                              Range ranges[25];
                              for (std::size_t c = cells.begin(); c < cells.end(); ++c) {
                                  const int count = cellRanges(c, ranges);
                                  auto forRanges = [&](auto&& g) {
                                      for (int r = 0; r < count; ++r)
                                          g(ranges[r].k0, ranges[r].k1);
                                  };
                                  for (std::uint32_t k = start[c]; k < start[c + 1]; ++k)
                                      f(std::size_t(order[k].second), forRanges);
                              }
                          });
    };
    auto laneWeights = [&](const float* xi, std::uint32_t kb, std::uint32_t k1, float* w,
                           float (*d)[kLanes]) {
        candidateWeights(sorted[0].data() + kb, sorted[1].data() + kb, sorted[2].data() + kb,
                         xi, k1 - kb, r2, invRadius, w, d[0], d[1], d[2]);
    };

    // Pass 1: weighted mean and covariance (from the sums of w, w d and w d d^T, d = x_j - x_i,
    // lane by lane in float, the lanes then added in order in double), the first centre, the
    // shape.
    std::vector<float> first(3 * n);
    std::vector<std::size_t> isolated(n, 0);
    forEachParticle([&](std::size_t i, auto&& forRanges) {
        alignas(64) float acc[11][kLanes];
        alignas(64) float w[kLanes];
        alignas(64) float d[3][kLanes];
        {
            const float xi[3] = {p[3 * i], p[3 * i + 1], p[3 * i + 2]};
            std::memset(acc, 0, sizeof acc);
            forRanges([&](std::uint32_t k0, std::uint32_t k1) {
                for (std::uint32_t kb = k0; kb < k1; kb += std::uint32_t(kLanes)) {
                    laneWeights(xi, kb, k1, w, d);
                    for (std::size_t l = 0; l < kLanes; ++l) {
                        const float wl = w[l];
                        acc[0][l] += wl;
                        acc[1][l] += wl * d[0][l];
                        acc[2][l] += wl * d[1][l];
                        acc[3][l] += wl * d[2][l];
                        acc[4][l] += wl * d[0][l] * d[0][l];
                        acc[5][l] += wl * d[1][l] * d[1][l];
                        acc[6][l] += wl * d[2][l] * d[2][l];
                        acc[7][l] += wl * d[0][l] * d[1][l];
                        acc[8][l] += wl * d[0][l] * d[2][l];
                        acc[9][l] += wl * d[1][l] * d[2][l];
                        acc[10][l] += wl > 0.0f ? 1.0f : 0.0f;
                    }
                }
            });
            double sum[11];
            for (int c = 0; c < 11; ++c) {
                sum[c] = 0.0;
                for (std::size_t l = 0; l < kLanes; ++l)
                    sum[c] += double(acc[c][l]);
            }
            // i itself is among its neighbours, with weight 1.
            const double wsum = sum[0];
            const double m[3] = {sum[1] / wsum, sum[2] / wsum, sum[3] / wsum};
            Eigen::Matrix3d cov;
            cov(0, 0) = sum[4] / wsum - m[0] * m[0];
            cov(1, 1) = sum[5] / wsum - m[1] * m[1];
            cov(2, 2) = sum[6] / wsum - m[2] * m[2];
            cov(0, 1) = cov(1, 0) = sum[7] / wsum - m[0] * m[1];
            cov(0, 2) = cov(2, 0) = sum[8] / wsum - m[0] * m[2];
            cov(1, 2) = cov(2, 1) = sum[9] / wsum - m[1] * m[2];
            const Eigen::Vector3d x(xi[0], xi[1], xi[2]);
            const Eigen::Vector3d mean = x + Eigen::Vector3d(m[0], m[1], m[2]);
            shape(i, x, mean, cov, int(std::lround(sum[10])) - 1, s, out, isolated[i]);
            for (int a = 0; a < 3; ++a)
                first[3 * i + std::size_t(a)] = out.centres[3 * i + std::size_t(a)];
        }
    });
    for (std::size_t v : isolated)
        out.isolated += v;

    // Pass 2 (inflation < 0): c_i += mu (sum_j w_ij c_j / sum_j w_ij - c_i) over the first
    // centres, with the weights of the original positions.
    if (s.inflation < 0.0f) {
        std::vector<float> firstSorted[3];
        for (int a = 0; a < 3; ++a) {
            firstSorted[a].assign(n + kLanes, 0.0f);
            for (std::size_t k = 0; k < n; ++k)
                firstSorted[a][k] = first[3 * std::size_t(order[k].second) + std::size_t(a)];
        }
        forEachParticle([&](std::size_t i, auto&& forRanges) {
            alignas(64) float acc[4][kLanes];
            alignas(64) float w[kLanes];
            alignas(64) float d[3][kLanes];
            {
                const float xi[3] = {p[3 * i], p[3 * i + 1], p[3 * i + 2]};
                const float* ci = &first[3 * i];
                std::memset(acc, 0, sizeof acc);
                forRanges([&](std::uint32_t k0, std::uint32_t k1) {
                    for (std::uint32_t kb = k0; kb < k1; kb += std::uint32_t(kLanes)) {
                        laneWeights(xi, kb, k1, w, d);
                        accumulateCentres(firstSorted[0].data() + kb, firstSorted[1].data() + kb,
                                          firstSorted[2].data() + kb, ci, w, acc[0], acc[1],
                                          acc[2], acc[3]);
                    }
                });
                double sum[4];
                for (int c = 0; c < 4; ++c) {
                    sum[c] = 0.0;
                    for (std::size_t l = 0; l < kLanes; ++l)
                        sum[c] += double(acc[c][l]);
                }
                for (int a = 0; a < 3; ++a)
                    out.centres[3 * i + std::size_t(a)] =
                        float(double(ci[a]) + double(s.inflation) * sum[1 + a] / sum[0]);
            }
        });
    }
    return out;
}

} // namespace sph::volume
