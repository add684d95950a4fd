/// @file Whitewater.cc
/// The fluid binned in cells of h (sorted by cell key, stable), 27 cells a query in key
/// order; per-particle loops in parallel, each writing its own slots.

#include "whitewater/Whitewater.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

#include <unistd.h>

namespace sph::whitewater {

namespace {

using V3 = std::array<double, 3>;

V3 load(const float* p, std::size_t i) { return {p[3 * i], p[3 * i + 1], p[3 * i + 2]}; }
double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const V3& a) { return std::sqrt(dot(a, a)); }

/// The fluid sorted into cells of size h.
class Cells {
public:
    Cells(const Fluid& f, double h) : mF(f), mH(h) {
        std::vector<std::pair<std::uint64_t, std::uint32_t>> order(f.count);
        for (std::size_t i = 0; i < f.count; ++i)
            order[i] = {key(cellOf(load(f.positions, i))), std::uint32_t(i)};
        std::stable_sort(order.begin(), order.end(),
                         [](const auto& a, const auto& b) { return a.first < b.first; });
        mIndex.resize(f.count);
        for (std::size_t k = 0; k < f.count; ++k) {
            if (k == 0 || order[k].first != order[k - 1].first) {
                mKeys.push_back(order[k].first);
                mStart.push_back(std::uint32_t(k));
            }
            mIndex[k] = order[k].second;
        }
        mStart.push_back(std::uint32_t(f.count));
    }

    /// Calls g(j, offset x_j - x, r) for every fluid particle j within h of @a x, in a fixed
    /// order.
    template <class G> void forNeighbours(const V3& x, G&& g) const {
        const std::array<std::int64_t, 3> c = cellOf(x);
        const double h2 = mH * mH;
        for (int dx = -1; dx <= 1; ++dx)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dz = -1; dz <= 1; ++dz) {
                    const std::uint64_t k = key({c[0] + dx, c[1] + dy, c[2] + dz});
                    const auto it = std::lower_bound(mKeys.begin(), mKeys.end(), k);
                    if (it == mKeys.end() || *it != k)
                        continue;
                    const std::size_t cell = std::size_t(it - mKeys.begin());
                    for (std::uint32_t q = mStart[cell]; q < mStart[cell + 1]; ++q) {
                        const std::uint32_t j = mIndex[q];
                        const V3 xj = load(mF.positions, j);
                        const V3 d = {xj[0] - x[0], xj[1] - x[1], xj[2] - x[2]};
                        const double r2 = dot(d, d);
                        if (r2 < h2)
                            g(j, d, std::sqrt(r2));
                    }
                }
    }

private:
    static constexpr std::int64_t kBias = std::int64_t(1) << 20;
    std::array<std::int64_t, 3> cellOf(const V3& x) const {
        std::array<std::int64_t, 3> c;
        for (int a = 0; a < 3; ++a) {
            const double t = std::floor(x[std::size_t(a)] / mH);
            c[std::size_t(a)] = std::int64_t(std::clamp(t, -double(kBias - 2), double(kBias - 2)));
        }
        return c;
    }
    static std::uint64_t key(const std::array<std::int64_t, 3>& c) {
        return (std::uint64_t(c[0] + kBias) << 42) | (std::uint64_t(c[1] + kBias) << 21) |
               std::uint64_t(c[2] + kBias);
    }
    const Fluid& mF;
    double mH;
    std::vector<std::uint64_t> mKeys;
    std::vector<std::uint32_t> mStart, mIndex;
};

void checkFluid(const Fluid& f) {
    if (f.count == 0)
        return;
    if (!f.positions || !f.velocities || !f.ids)
        throw WhitewaterError("fluid: positions, velocities and ids are all needed");
    for (std::size_t i = 0; i < 3 * f.count; ++i)
        if (!std::isfinite(f.positions[i]) || !std::isfinite(f.velocities[i])) {
            std::ostringstream msg;
            msg << "fluid particle " << i / 3 << ": position or velocity is not finite";
            throw WhitewaterError(msg.str());
        }
}

std::uint64_t splitMix(std::uint64_t z) {
    z += 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

} // namespace

double hashUniform(std::uint64_t seed, std::uint64_t a, std::uint64_t b, std::uint64_t c) {
    const std::uint64_t z = splitMix(splitMix(splitMix(splitMix(seed) ^ a) ^ b) ^ c);
    return double(z >> 11) * (1.0 / 9007199254740992.0);
}

void validate(const Settings& s) {
    auto fail = [](const std::string& what) { throw WhitewaterError("whitewater settings: " + what); };
    auto positive = [&](const char* name, float v) {
        if (!(std::isfinite(v) && v > 0.0f))
            fail(std::string(name) + " = " + std::to_string(v) + " is not a finite positive number");
    };
    auto range = [&](const char* name, const Clamp& c) {
        if (!(std::isfinite(c.lo) && std::isfinite(c.hi) && c.lo >= 0.0f && c.hi > c.lo))
            fail(std::string(name) + " = [" + std::to_string(c.lo) + ", " + std::to_string(c.hi) +
                 "] is not a range 0 <= lo < hi");
    };
    positive("supportRadius", s.supportRadius);
    range("trappedAir", s.trappedAir);
    range("waveCrest", s.waveCrest);
    range("kineticEnergy", s.kineticEnergy);
    if (!(s.trappedAirRate >= 0.0f && s.trappedAirRate < 1e6f))
        fail("trappedAirRate = " + std::to_string(s.trappedAirRate) + " is not in [0, 1e6)");
    if (!(s.waveCrestRate >= 0.0f && s.waveCrestRate < 1e6f))
        fail("waveCrestRate = " + std::to_string(s.waveCrestRate) + " is not in [0, 1e6)");
    if (!(s.crestAlignment >= -1.0f && s.crestAlignment <= 1.0f))
        fail("crestAlignment = " + std::to_string(s.crestAlignment) + " is not in [-1, 1]");
    if (!(s.surfaceThreshold > 0.0f && s.surfaceThreshold < 1.0f))
        fail("surfaceThreshold = " + std::to_string(s.surfaceThreshold) + " is not in (0, 1)");
    positive("emitRadius", s.emitRadius);
    if (!(s.sprayBelow >= 0 && s.bubbleAbove >= s.sprayBelow))
        fail("sprayBelow and bubbleAbove = " + std::to_string(s.sprayBelow) + ", " +
             std::to_string(s.bubbleAbove) + " are not 0 <= sprayBelow <= bubbleAbove");
    positive("foamLifetime", s.foamLifetime);
    if (!(s.buoyancy >= 0.0f && std::isfinite(s.buoyancy)))
        fail("buoyancy = " + std::to_string(s.buoyancy) + " is not a finite number >= 0");
    if (!(s.drag >= 0.0f && s.drag <= 1.0f))
        fail("drag = " + std::to_string(s.drag) + " is not in [0, 1]");
    for (int a = 0; a < 3; ++a) {
        if (!std::isfinite(s.gravity[a]))
            fail("gravity is not finite");
        if (!(s.boundsLo[a] < s.boundsHi[a]))
            fail("bounds are empty");
    }
}

float clampPotential(float value, const Clamp& c) {
    return (std::min(value, c.hi) - std::min(value, c.lo)) / (c.hi - c.lo);
}

namespace {

/// potentials() over @a cells, the grid of @a f (checked already).
Potentials potentialsIn(const Fluid& f, const Cells& cells, const Settings& s) {
    const std::size_t n = f.count;
    Potentials out;
    out.trappedAir.assign(n, 0.0f);
    out.waveCrest.assign(n, 0.0f);
    out.kineticEnergy.assign(n, 0.0f);
    if (n == 0)
        return out;
    const double h = s.supportRadius;
    // Surface normals: minus the weighted mean offset of the neighbours, where it is long.
    std::vector<float> normal(3 * n, 0.0f);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 256),
                      [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i < r.end(); ++i) {
            V3 m = {0, 0, 0};
            double wsum = 0;
            cells.forNeighbours(load(f.positions, i), [&](std::uint32_t, const V3& d, double q) {
                const double w = 1.0 - q / h;
                wsum += w;
                for (int a = 0; a < 3; ++a)
                    m[std::size_t(a)] += w * d[std::size_t(a)];
            });
            for (auto& c : m)
                c /= wsum; // i itself has weight 1
            const double len = norm(m);
            if (len > double(s.surfaceThreshold) * h)
                for (int a = 0; a < 3; ++a)
                    normal[3 * i + std::size_t(a)] = float(-m[std::size_t(a)] / len);
        }
    });
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 256),
                      [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i < r.end(); ++i) {
            const V3 vi = load(f.velocities, i), ni = load(normal.data(), i);
            const bool surface = dot(ni, ni) > 0.0;
            double ta = 0.0, wc = 0.0;
            cells.forNeighbours(load(f.positions, i), [&](std::uint32_t j, const V3& d, double q) {
                if (j == i || q <= 0.0)
                    return;
                const double w = 1.0 - q / h;
                // x_ij = -d, v_ij = v_i - v_j.
                const V3 vj = load(f.velocities, j);
                const V3 vij = {vi[0] - vj[0], vi[1] - vj[1], vi[2] - vj[2]};
                const double speed = norm(vij);
                if (speed > 0.0)
                    ta += speed * (1.0 + dot(vij, d) / (speed * q)) * w; // 1 - v^_ij . x^_ij
                if (surface) {
                    const V3 nj = load(normal.data(), j);
                    if (dot(nj, nj) > 0.0 && dot(d, ni) < 0.0)
                        wc += (1.0 - dot(ni, nj)) * w;
                }
            });
            const double speed = norm(vi);
            if (!(surface && speed > 0.0 && dot(vi, ni) / speed >= double(s.crestAlignment)))
                wc = 0.0;
            out.trappedAir[i] = float(ta);
            out.waveCrest[i] = float(wc);
            out.kineticEnergy[i] = float(0.5 * dot(vi, vi));
        }
    });
    return out;
}

} // namespace

Potentials potentials(const Fluid& f, const Settings& s) {
    validate(s);
    checkFluid(f);
    return potentialsIn(f, Cells(f, s.supportRadius), s);
}

} // namespace sph::whitewater

namespace sph::whitewater {

Simulator::Simulator(const Settings& s) : mS(s) { validate(s); }

void Simulator::setBounds(const float* lo, const float* hi) {
    Settings s = mS;
    for (int a = 0; a < 3; ++a) {
        s.boundsLo[a] = lo[a];
        s.boundsHi[a] = hi[a];
    }
    validate(s);
    mS = s;
}

StepCounts Simulator::advance(const Fluid& fluid, double dt, std::uint64_t step) {
    checkFluid(fluid);
    if (!(std::isfinite(dt) && dt > 0.0)) {
        std::ostringstream msg;
        msg << "whitewater: time step " << dt << " is not a finite positive number";
        throw WhitewaterError(msg.str());
    }
    const double h = mS.supportRadius, h2 = h * h;
    const V3 g = {mS.gravity[0], mS.gravity[1], mS.gravity[2]};
    Diffuse& p = mParticles;
    StepCounts counts;

    // 1. Move through dt with the previous frame's fluid.
    if (!mPrevIds.empty() && p.size() > 0) {
        const Fluid prev{mPrevIds.size(), mPrevX.data(), mPrevV.data(), mPrevIds.data()};
        const Cells cells(prev, h);
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, p.size(), 256),
                          [&](const tbb::blocked_range<std::size_t>& r) {
            for (std::size_t k = r.begin(); k < r.end(); ++k) {
                V3 x = load(p.positions.data(), k), v = load(p.velocities.data(), k);
                V3 vf = {0, 0, 0};
                double wsum = 0.0;
                if (p.kinds[k] != Kind::Spray)
                    cells.forNeighbours(x, [&](std::uint32_t j, const V3&, double q) {
                        const double t = 1.0 - q * q / h2, w = t * t * t;
                        wsum += w;
                        for (int a = 0; a < 3; ++a)
                            vf[std::size_t(a)] += w * prev.velocities[3 * j + std::size_t(a)];
                    });
                if (wsum > 0.0)
                    for (auto& c : vf)
                        c /= wsum;
                for (int a = 0; a < 3; ++a) {
                    const std::size_t b = std::size_t(a);
                    switch (wsum > 0.0 ? p.kinds[k] : Kind::Spray) {
                    case Kind::Spray: v[b] += g[b] * dt; break;
                    case Kind::Foam: v[b] = vf[b]; break;
                    case Kind::Bubble:
                        v[b] += -double(mS.buoyancy) * g[b] * dt + double(mS.drag) * (vf[b] - v[b]);
                        break;
                    }
                    x[b] += v[b] * dt;
                    p.positions[3 * k + b] = float(x[b]);
                    p.velocities[3 * k + b] = float(v[b]);
                }
                if (p.kinds[k] == Kind::Foam)
                    p.life[k] = float(double(p.life[k]) - dt);
            }
        });
    }

    // 2. Classify against this frame's fluid; 3. remove expired foam and the lost.
    const Cells cells(fluid, h);
    auto classify = [&](const V3& x) {
        int count = 0;
        cells.forNeighbours(x, [&](std::uint32_t, const V3&, double) { ++count; });
        return count < mS.sprayBelow ? Kind::Spray
                                     : (count > mS.bubbleAbove ? Kind::Bubble : Kind::Foam);
    };
    auto inside = [&](const float* x) {
        for (int a = 0; a < 3; ++a)
            if (!(x[a] >= mS.boundsLo[a] && x[a] <= mS.boundsHi[a]))
                return false;
        return true;
    };
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, p.size(), 256),
                      [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t k = r.begin(); k < r.end(); ++k)
            p.kinds[k] = classify(load(p.positions.data(), k));
    });
    std::size_t kept = 0;
    for (std::size_t k = 0; k < p.size(); ++k) {
        const bool expired = p.kinds[k] == Kind::Foam && !(p.life[k] > 0.0f);
        if (expired || !inside(&p.positions[3 * k]))
            continue;
        for (int a = 0; a < 3; ++a) {
            p.positions[3 * kept + std::size_t(a)] = p.positions[3 * k + std::size_t(a)];
            p.velocities[3 * kept + std::size_t(a)] = p.velocities[3 * k + std::size_t(a)];
        }
        p.ids[kept] = p.ids[k];
        p.kinds[kept] = p.kinds[k];
        p.life[kept] = p.life[k];
        ++kept;
    }
    counts.removed = p.size() - kept;
    p.positions.resize(3 * kept);
    p.velocities.resize(3 * kept);
    p.ids.resize(kept);
    p.kinds.resize(kept);
    p.life.resize(kept);

    // 4. Emit from this frame's potentials.
    const Potentials pot = potentialsIn(fluid, cells, mS);
    const std::size_t n = fluid.count;
    std::vector<std::uint32_t> emitted(n + 1, 0);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 512),
                      [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i < r.end(); ++i) {
            const double rate =
                double(clampPotential(pot.kineticEnergy[i], mS.kineticEnergy)) *
                (double(mS.trappedAirRate) * clampPotential(pot.trappedAir[i], mS.trappedAir) +
                 double(mS.waveCrestRate) * clampPotential(pot.waveCrest[i], mS.waveCrest));
            const double xi = hashUniform(mS.seed, fluid.ids[i], step, 0);
            emitted[i] = std::uint32_t(std::floor(std::min(rate * dt + xi, 1e6)));
        }
    });
    std::vector<std::size_t> offset(n + 1, 0);
    for (std::size_t i = 0; i < n; ++i)
        offset[i + 1] = offset[i] + emitted[i];
    const std::size_t fresh = offset[n];
    p.positions.resize(3 * (kept + fresh));
    p.velocities.resize(3 * (kept + fresh));
    p.ids.resize(kept + fresh);
    p.kinds.resize(kept + fresh);
    p.life.resize(kept + fresh);
    constexpr double kTwoPi = 6.283185307179586;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 512),
                      [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i < r.end(); ++i) {
            if (emitted[i] == 0)
                continue;
            const V3 xi = load(fluid.positions, i), vi = load(fluid.velocities, i);
            const double speed = norm(vi);
            // An orthonormal e1, e2 across the velocity.
            const V3 t = speed > 0.0 ? V3{vi[0] / speed, vi[1] / speed, vi[2] / speed}
                                     : V3{0, 1, 0};
            const V3 helper = std::abs(t[0]) < 0.9 ? V3{1, 0, 0} : V3{0, 1, 0};
            V3 e1 = {t[1] * helper[2] - t[2] * helper[1], t[2] * helper[0] - t[0] * helper[2],
                     t[0] * helper[1] - t[1] * helper[0]};
            const double l1 = norm(e1);
            for (auto& c : e1)
                c /= l1;
            const V3 e2 = {t[1] * e1[2] - t[2] * e1[1], t[2] * e1[0] - t[0] * e1[2],
                           t[0] * e1[1] - t[1] * e1[0]};
            for (std::uint32_t k = 0; k < emitted[i]; ++k) {
                const std::uint64_t draw = 4 * std::uint64_t(k);
                const double rr = double(mS.emitRadius) *
                                  std::sqrt(hashUniform(mS.seed, fluid.ids[i], step, draw + 1));
                const double th = kTwoPi * hashUniform(mS.seed, fluid.ids[i], step, draw + 2);
                const double along = hashUniform(mS.seed, fluid.ids[i], step, draw + 3) * dt;
                const double lifeShare = hashUniform(mS.seed, fluid.ids[i], step, draw + 4);
                const std::size_t q = kept + offset[i] + k;
                V3 x;
                for (int a = 0; a < 3; ++a) {
                    const std::size_t b = std::size_t(a);
                    x[b] = xi[b] + rr * (std::cos(th) * e1[b] + std::sin(th) * e2[b]) +
                           along * vi[b];
                    p.positions[3 * q + b] = float(x[b]);
                    p.velocities[3 * q + b] = float(vi[b]);
                }
                p.ids[q] = mNextId + offset[i] + k;
                p.kinds[q] = classify(x);
                p.life[q] = float(double(mS.foamLifetime) * (0.5 + 0.5 * lifeShare));
            }
        }
    });
    mNextId += fresh;
    counts.generated = fresh;
    for (Kind k : p.kinds) {
        counts.spray += k == Kind::Spray;
        counts.foam += k == Kind::Foam;
        counts.bubbles += k == Kind::Bubble;
    }

    // 5. This frame's fluid moves the particles next time.
    mPrevX.assign(fluid.positions, fluid.positions + 3 * n);
    mPrevV.assign(fluid.velocities, fluid.velocities + 3 * n);
    mPrevIds.assign(fluid.ids, fluid.ids + n);
    return counts;
}

void writePointCloud(const std::string& path, const Diffuse& p) {
    const std::string tmp = path + ".tmp." + std::to_string(::getpid());
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out)
            throw WhitewaterError(path + ": cannot be written");
        out << "ply\nformat binary_little_endian 1.0\ncomment sphvdb whitewater: kind 0 spray, "
               "1 foam, 2 bubble\nelement vertex "
            << p.size()
            << "\nproperty float x\nproperty float y\nproperty float z\nproperty float vx\n"
               "property float vy\nproperty float vz\nproperty uchar kind\nproperty uint id\n"
               "end_header\n";
        std::vector<char> row(6 * 4 + 1 + 4);
        for (std::size_t k = 0; k < p.size(); ++k) {
            std::memcpy(row.data(), &p.positions[3 * k], 12);
            std::memcpy(row.data() + 12, &p.velocities[3 * k], 12);
            row[24] = char(p.kinds[k]);
            const std::uint32_t id = std::uint32_t(p.ids[k]);
            std::memcpy(row.data() + 25, &id, 4);
            out.write(row.data(), std::streamsize(row.size()));
        }
        out.flush();
        if (!out) {
            std::error_code ec;
            std::filesystem::remove(tmp, ec);
            throw WhitewaterError(path + ": writing failed (disk full?)");
        }
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) {
        std::filesystem::remove(tmp, ec);
        throw WhitewaterError(path + ": cannot be renamed into place");
    }
}

} // namespace sph::whitewater
