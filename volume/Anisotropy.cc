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

    const double radius = double(s.radiusFactor) * double(supportRadius);
    const double r2 = radius * radius;
    const float* p = view.positions;
    std::vector<std::pair<std::uint64_t, std::uint32_t>> order(n);
    std::vector<std::array<std::int64_t, 3>> cell(n);
    for (std::size_t i = 0; i < n; ++i) {
        for (int a = 0; a < 3; ++a) {
            const double t = double(p[3 * i + std::size_t(a)]) / radius;
            if (!(std::abs(t) < kMaxCell)) {
                std::ostringstream msg;
                msg << "particle " << i << ": position is not finite or lies more than "
                    << kMaxCell << " neighbourhood radii (" << radius << " m) from the origin";
                throw RasterError(msg.str());
            }
            cell[i][std::size_t(a)] = std::int64_t(std::floor(t));
        }
        order[i] = {cellKey(cell[i][0], cell[i][1], cell[i][2]), std::uint32_t(i)};
    }
    tbb::parallel_sort(order.begin(), order.end());
    std::vector<std::uint64_t> keys;
    std::vector<std::uint32_t> start;
    for (std::size_t k = 0; k < n; ++k) {
        if (k == 0 || order[k].first != order[k - 1].first) {
            keys.push_back(order[k].first);
            start.push_back(std::uint32_t(k));
        }
    }
    start.push_back(std::uint32_t(n));

    std::vector<std::size_t> isolated(n, 0);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1024), [&](const tbb::blocked_range<std::size_t>& range) {
        std::vector<std::uint32_t> nb;
        std::vector<double> w;
        for (std::size_t i = range.begin(); i < range.end(); ++i) {
            const Eigen::Vector3d xi(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
            nb.clear();
            w.clear();
            // Cells in increasing key order: x, then y, then z offsets.
            for (int dx = -1; dx <= 1; ++dx)
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dz = -1; dz <= 1; ++dz) {
                        const std::uint64_t key =
                            cellKey(cell[i][0] + dx, cell[i][1] + dy, cell[i][2] + dz);
                        const auto it = std::lower_bound(keys.begin(), keys.end(), key);
                        if (it == keys.end() || *it != key)
                            continue;
                        const std::size_t c = std::size_t(it - keys.begin());
                        for (std::uint32_t k = start[c]; k < start[c + 1]; ++k) {
                            const std::uint32_t j = order[k].second;
                            const Eigen::Vector3d d =
                                Eigen::Vector3d(p[3 * j], p[3 * j + 1], p[3 * j + 2]) - xi;
                            const double q2 = d.squaredNorm();
                            if (q2 < r2) {
                                const double q = std::sqrt(q2) / radius;
                                nb.push_back(j);
                                w.push_back(1.0 - q * q * q);
                            }
                        }
                    }
            double wsum = 0.0;
            Eigen::Vector3d mean = Eigen::Vector3d::Zero();
            for (std::size_t k = 0; k < nb.size(); ++k) {
                const std::uint32_t j = nb[k];
                wsum += w[k];
                mean += w[k] * Eigen::Vector3d(p[3 * j], p[3 * j + 1], p[3 * j + 2]);
            }
            mean /= wsum; // i itself is among its neighbours, with weight 1
            Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
            for (std::size_t k = 0; k < nb.size(); ++k) {
                const std::uint32_t j = nb[k];
                const Eigen::Vector3d d = Eigen::Vector3d(p[3 * j], p[3 * j + 1], p[3 * j + 2]) - mean;
                cov += w[k] * d * d.transpose();
            }
            cov /= wsum;
            shape(i, xi, mean, cov, int(nb.size()) - 1, s, out, isolated[i]);
        }
    });
    for (std::size_t v : isolated)
        out.isolated += v;
    return out;
}

} // namespace sph::volume
