/// validate_resting_pool: issue 13's pool at rest. Reads a scene (a pool in a box tank) with
/// sph_sim's --set overrides and prints per frame, from the particles themselves:
///   - the fastest particle's speed / sqrt(2 g H) and where it is (height, distance to the
///     nearest side wall, in spacings);
///   - the least-squares vertical pressure gradient of the particle pressures (interior
///     particles: more than a support from the walls, the floor and the free surface)
///     divided by rho0 g;
///   - the mean density / rho0 of the top two layers and of the bulk below them;
///   - the rms and 99th-percentile speeds / sqrt(2 g H);
///   - from the frame's `density` grid as sph_sim rasterises it (the run's density kernel,
///     voxel output.voxelSize), averaged over the voxel rows 4 cm or more from the side
///     walls: the vertical gradient of the pressure the equation of state gives its values
///     (p = B ((rho/rho0)^gamma - 1), rows more than a support from the floor and the
///     surface) over rho0 g, and the densest row within 3 cm of the surface (the highest row
///     at or above 0.5) over the rows 5 to 7 cm below it;
/// and at the last frame a table per layer of height d: mean vertical velocity, pressure and
/// density (an odd-even pattern there is the lattice's pressure mode, docs/physics.md).
///   validate_resting_pool SCENE FRAMES [KEY=VALUE ...]
#include "solver/SceneReader.h"
#include "solver/Simulation.h"
#include "volume/Rasterize.h"

#include <SimRun.h>

#include <openvdb/openvdb.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

int main(int argc, char** argv) {
    using namespace sph;
    if (argc < 3) {
        std::fprintf(stderr, "usage: validate_resting_pool SCENE FRAMES [KEY=VALUE ...]\n");
        return 2;
    }
    try {
        const std::vector<std::string> sets(argv + 3, argv + argc);
        const Scene s = readScene(argv[1], sets);
        const int frames = std::atoi(argv[2]);
        if (frames < 1) throw std::invalid_argument("FRAMES must be at least 1");
        Simulation sim(s);
        // time.settle: the run relaxes first and its frame 1 starts at rest (t = 0).
        if (s.time.settle > 0.0) {
            const Simulation::SettleStats settled = sim.settle();
            std::printf("settled %g s (damping time %g s) in %d sub-steps; the fastest particle "
                        "%.3g m/s when let go\n",
                        s.time.settle, s.time.settleDamping, settled.substeps, settled.maxSpeed);
        }
        const float d = s.particleSpacing, g = -s.gravity.y(), rho0 = s.fluid.restDensity;
        const float h = s.supportRadius();
        const Box& c = s.container;
        // The distance to the nearest side wall (not the floor).
        auto sideWall = [&](const Vec3& x) {
            return std::min(
                {x.x() - c.min.x(), c.max.x() - x.x(), x.z() - c.min.z(), c.max.z() - x.z()});
        };
        float depth = 0.0f;
        for (const Vec3& x : sim.fluid().x) depth = std::max(depth, x.y() + 0.5f * d);
        const double vff = std::sqrt(2.0 * g * (depth - c.min.y()));
        std::printf("%zu particles, H = %.3f m, sqrt(2 g H) = %.3f m/s, solver %s\n",
                    sim.fluid().size(), depth - c.min.y(), vff, sim.pressureSolverName().c_str());
        std::printf("| frame | t | max speed / sqrt(2gH) | at height / d | from wall / d | "
                    "dp/dy / (rho0 g) | top 2 layers rho/rho0 | bulk rho/rho0 | sub-steps | rms "
                    "speed / sqrt(2gH) | 99th percentile | grid: EOS dp/dy / (rho0 g) | grid: "
                    "densest row near the top / bulk |\n"
                    "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
        openvdb::initialize();
        const volume::RasterSettings raster = tools::frameRasterSettings(s, sim);
        // The grid's rows: EOS slope and the densest row near the top over the bulk.
        auto gridProfile = [&](const FluidParticles& p) {
            volume::ParticleView view;
            view.count = p.size();
            view.positions = reinterpret_cast<const float*>(p.x.data());
            const openvdb::FloatGrid::Ptr grid = volume::rasterizeDensity(view, raster);
            const double vox = raster.voxelSize;
            std::map<int, std::pair<double, double>> rows; // j -> (sum, count)
            for (auto it = grid->cbeginValueOn(); it; ++it) {
                const openvdb::Vec3d w = grid->indexToWorld(it.getCoord());
                const double wall = std::min(
                    {w.x() - c.min.x(), c.max.x() - w.x(), w.z() - c.min.z(), c.max.z() - w.z()});
                if (wall < 0.04)
                    continue;
                auto& r = rows[it.getCoord().y()];
                r.first += *it;
                r.second += 1;
            }
            int topRow = std::numeric_limits<int>::min();
            for (const auto& [j, r] : rows)
                if (r.first / r.second >= 0.5)
                    topRow = std::max(topRow, j);
            const double B = rho0 * s.fluid.speedOfSound * s.fluid.speedOfSound / s.fluid.taitGamma;
            double sy = 0, sp = 0, syy = 0, syp = 0, n = 0, densest = 0, bulk = 0, nb = 0;
            for (const auto& [j, r] : rows) {
                const double y = j * vox, rho = r.first / r.second;
                const double below = (topRow - j) * vox;
                if (y - c.min.y() > h && below > h) {
                    const double pe = B * (std::pow(rho, double(s.fluid.taitGamma)) - 1.0);
                    sy += y;
                    sp += pe;
                    syy += y * y;
                    syp += y * pe;
                    ++n;
                }
                if (below >= 0.0 && below <= 0.03)
                    densest = std::max(densest, rho);
                if (below >= 0.05 && below <= 0.07) {
                    bulk += rho;
                    ++nb;
                }
            }
            const double slope = n > 1 ? (n * syp - sy * sp) / (n * syy - sy * sy) : 0.0;
            return std::make_pair(-slope / (rho0 * g), nb > 0 ? densest / (bulk / nb) : 0.0);
        };
        std::ostringstream layers;
        for (int f = 0; f < frames; ++f) {
            const FrameStats st = sim.advanceFrame();
            const FluidParticles& p = sim.fluid();
            float top = -1e30f;
            for (const Vec3& x : p.x) top = std::max(top, x.y());
            std::size_t fastest = 0;
            double sy = 0, sp = 0, syy = 0, syp = 0, n = 0, rhoTop = 0, nTop = 0, rhoBulk = 0,
                   nBulk = 0;
            for (std::size_t i = 0; i < p.size(); ++i) {
                const Vec3& x = p.x[i];
                if (p.v[i].squaredNorm() > p.v[fastest].squaredNorm()) fastest = i;
                const float wall = sideWall(x);
                if (top - x.y() < 1.5f * d) {
                    rhoTop += p.rho[i] / rho0;
                    ++nTop;
                } else if (wall > h && x.y() - c.min.y() > h) {
                    rhoBulk += p.rho[i] / rho0;
                    ++nBulk;
                }
                if (wall > h && x.y() - c.min.y() > h && top - x.y() > h) {
                    sy += x.y();
                    sp += p.p[i];
                    syy += x.y() * x.y();
                    syp += x.y() * p.p[i];
                    ++n;
                }
            }
            std::vector<float> speeds;
            for (const Vec3& v : p.v) speeds.push_back(v.norm());
            std::sort(speeds.begin(), speeds.end());
            double ms = 0;
            for (float v : speeds) ms += v * v;
            const double rms = std::sqrt(ms / speeds.size()), p99 = speeds[speeds.size() * 99 / 100];
            if (f + 1 == frames) {
                std::vector<double> vy(64, 0), pp(64, 0), rr(64, 0), cnt(64, 0);
                for (std::size_t i = 0; i < p.size(); ++i) {
                    const int k = std::min(63, static_cast<int>((p.x[i].y() - c.min.y()) / d));
                    vy[k] += p.v[i].y(); pp[k] += p.p[i]; rr[k] += p.rho[i] / rho0; cnt[k] += 1;
                }
                // Where the motion is: rms speed by depth below the top particle (in layers
                // of d) and by distance to the nearest side wall (within 1.5 d or not).
                double e2[4][2] = {}, en[4][2] = {};
                for (std::size_t i = 0; i < p.size(); ++i) {
                    const Vec3& x = p.x[i];
                    const float wall = sideWall(x);
                    const int k = std::min(3, static_cast<int>((top - x.y()) / d + 0.5f));
                    const int w = wall < 1.5f * d ? 0 : 1;
                    e2[k][w] += p.v[i].squaredNorm();
                    en[k][w] += 1;
                }
                layers << "\nAt the last frame, rms speed / sqrt(2gH) by depth and wall "
                          "distance:\n\n| layer from the top | within 1.5 d of a side wall | "
                          "farther |\n|---|---|---|\n";
                for (int k = 0; k < 4; ++k) {
                    char row[160];
                    std::snprintf(row, sizeof row, "| %s | %.4f (%g) | %.4f (%g) |\n",
                                  k < 3 ? std::to_string(k).c_str() : "3 and below",
                                  en[k][0] ? std::sqrt(e2[k][0] / en[k][0]) / vff : 0.0, en[k][0],
                                  en[k][1] ? std::sqrt(e2[k][1] / en[k][1]) / vff : 0.0, en[k][1]);
                    layers << row;
                }
                layers << "\nAt the last frame, per layer of height d above the floor:\n\n"
                       << "| layer | particles | mean v_y / sqrt(2gH) | mean p / (rho0 g d) | "
                          "mean rho / rho0 |\n|---|---|---|---|---|\n";
                char row[160];
                for (int k = 0; k < 64; ++k)
                    if (cnt[k] > 0) {
                        std::snprintf(row, sizeof row, "| %d | %g | %.5f | %.3f | %.5f |\n", k,
                                      cnt[k], vy[k] / cnt[k] / vff,
                                      pp[k] / cnt[k] / (rho0 * g * d), rr[k] / cnt[k]);
                        layers << row;
                    }
            }
            const double slope = n > 1 ? (n * syp - sy * sp) / (n * syy - sy * sy) : 0.0;
            const Vec3& xf = p.x[fastest];
            const float wall = sideWall(xf);
            const auto [gridSlope, packing] = gridProfile(p);
            std::printf("| %d | %.3f | %.4f | %.1f | %.1f | %.4f | %.4f | %.4f | %d | %.4f | %.4f "
                        "| %.4f | %.4f |\n",
                        st.frame, st.time, p.v[fastest].norm() / vff, (xf.y() - c.min.y()) / d,
                        wall / d, -slope / (rho0 * g), nTop ? rhoTop / nTop : 0.0,
                        nBulk ? rhoBulk / nBulk : 0.0, st.substeps, rms / vff, p99 / vff, gridSlope,
                        packing);
        }
        std::printf("%s", layers.str().c_str());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "validate_resting_pool: %s\n", e.what());
        return 1;
    }
}
