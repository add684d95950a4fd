#pragma once
/// @file RestingColumn.h
/// The resting-column (hydrostatics) case of docs/validation.md, shared by the test
/// (tests/solver/TestPhysics.cc) and the benchmark tool (bench/solver/validate_resting_column):
/// a 0.2 x 0.4 x 0.2 m column of water (d = 0.02 m, 10 x 20 x 10 particles, c_s = 20 m/s) in a
/// 0.6 m high box, and what is measured on it. Header-only: it only drives a Simulation.

#include "solver/Simulation.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace sph {
namespace validation {

inline Scene restingColumnScene() {
    Scene s;
    s.name = "resting_column";
    s.particleSpacing = 0.02f;
    s.container = {Vec3(0, 0, 0), Vec3(0.2f, 0.6f, 0.2f)};
    FluidBlock b;
    b.shape.box = {Vec3(0, 0, 0), Vec3(0.2f, 0.4f, 0.2f)};
    s.fluidBlocks.push_back(b);
    s.fluid.speedOfSound = 20.0f;
    return s;
}

/// M_yy = sum_j V_j (y_j - y_i) dW_spiky/dy(r_ij), V_j = m / rho_j, averaged over the particles
/// of `sim` inside `region` (all fluid particles are neighbours). The SPH pressure gradient of
/// a linear field p = G y is M_yy G instead of G, so a fluid at rest needs the slope
/// rho0 g / M_yy. On the cubic lattice with h = 2d, M_yy = 0.947.
inline double spikyGradientFactor(const Simulation& sim, const Box& region) {
    const FluidParticles& f = sim.fluid();
    const Kernels k(sim.supportRadius());
    double sum = 0.0;
    int count = 0;
    for (std::size_t i = 0; i < f.size(); ++i) {
        if ((f.x[i].array() < region.min.array()).any() || (f.x[i].array() > region.max.array()).any())
            continue;
        double m = 0.0;
        for (std::size_t j = 0; j < f.size(); ++j) {
            const Vec3 r = f.x[i] - f.x[j];
            m -= sim.particleMass() / f.rho[j] * r.y() * r.y() * k.gradFactor(r.norm());
        }
        sum += m;
        ++count;
    }
    return count > 0 ? sum / count : 0.0;
}

struct RestingColumnResult {
    double rmsSpeed = 0.0;        ///< rms speed over particles and the averaged frames, m/s
    double freeFallSpeed = 0.0;   ///< sqrt(2 g H0), m/s
    double meanCompression = 0.0; ///< mean of max(rho - rho0, 0) / rho0 over the averaged frames
    double slope = 0.0;           ///< least-squares -dp/dy over the interior layers / (rho0 g)
    double gradientFactor = 0.0;  ///< spikyGradientFactor in the interior at the end
    double lowest = 0.0;          ///< mean height of the 100 lowest particles at the end / d
    double top = 0.0;             ///< height of the highest particle + d/2 at the end / d
    std::vector<double> layerPressure, layerHeight; ///< per layer of height d, time-averaged
    int substeps = 0;
};

/// Runs `frames` frames and averages the last `averaged` of them. Layers are bins of height d;
/// the slope is fitted over layers 2 to 15 (away from the floor and the free surface, whose
/// kernel-deficient particles have p = 0).
inline RestingColumnResult measureRestingColumn(Simulation& sim, int frames, int averaged) {
    const Scene& s = sim.scene();
    const float d = s.particleSpacing, g = -s.gravity.y(), rho0 = s.fluid.restDensity;
    const float height = s.fluidBlocks.front().shape.box.max.y();
    const int layers = static_cast<int>(std::lround(height / d));
    RestingColumnResult out;
    std::vector<double> pSum(layers, 0.0), ySum(layers, 0.0);
    std::vector<long> count(layers, 0);
    double keSum = 0.0;
    for (int f = 0; f < frames; ++f) {
        const FrameStats st = sim.advanceFrame();
        out.substeps += st.substeps;
        if (f < frames - averaged) continue;
        keSum += st.kineticEnergy;
        out.meanCompression += st.meanDensityError / averaged;
        const FluidParticles& fl = sim.fluid();
        for (std::size_t i = 0; i < fl.size(); ++i) {
            const int k = static_cast<int>(std::floor(fl.x[i].y() / d));
            if (k < 0 || k >= layers) continue;
            pSum[k] += fl.p[i];
            ySum[k] += fl.x[i].y();
            ++count[k];
        }
    }
    const FluidParticles& fl = sim.fluid();
    out.freeFallSpeed = std::sqrt(2.0 * g * height);
    out.rmsSpeed = std::sqrt(2.0 * keSum / averaged / (fl.size() * sim.particleMass()));
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int n = 0;
    for (int k = 0; k < layers; ++k) {
        out.layerPressure.push_back(count[k] ? pSum[k] / count[k] : 0.0);
        out.layerHeight.push_back(count[k] ? ySum[k] / count[k] : 0.0);
        if (k < 2 || k > 15 || count[k] == 0) continue;
        const double x = out.layerHeight[k], y = out.layerPressure[k];
        sx += x, sy += y, sxx += x * x, sxy += x * y, ++n;
    }
    out.slope = -(n * sxy - sx * sy) / (n * sxx - sx * sx) / (rho0 * g);
    const Box interior{Vec3(0.05f, 0.1f, 0.05f), Vec3(0.15f, 0.28f, 0.15f)};
    out.gradientFactor = spikyGradientFactor(sim, interior);
    std::vector<float> ys;
    for (const Vec3& x : fl.x) ys.push_back(x.y());
    std::sort(ys.begin(), ys.end());
    for (int i = 0; i < 100; ++i) out.lowest += ys[i] / (100.0 * d);
    out.top = ys.back() / d + 0.5;
    return out;
}

} // namespace validation
} // namespace sph
