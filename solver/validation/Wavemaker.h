#pragma once
/// @file Wavemaker.h
/// The piston-wavemaker validation case of docs/validation.md, shared by the test
/// (tests/solver/TestPhysics.cc) and the benchmark tool (bench/solver/validate_wavemaker):
/// a box piston at the left end of a long flume of still-water depth h (free-slip walls, a
/// thin slab in z, so the flow is two-dimensional) oscillates horizontally with stroke S
/// (an obstacle with an Oscillation motion, d(t) = (S/2) sin(omega t)) and sends a train of
/// progressive waves down the flume. Linear wavemaker theory (Biesel 1951; Dean and
/// Dalrymple, "Water wave mechanics for engineers and scientists", 1991, ch. 6, eq. 6.18 for a
/// piston) gives the height of the progressive wave far from the paddle,
///   H / S = 2 (cosh(2 k h) - 1) / (sinh(2 k h) + 2 k h),   omega^2 = g k tanh(k h),
/// once the evanescent (standing, exponentially decaying) modes have died out, which they
/// have 2 depths from the paddle (the first decays as exp(-k_1 x), omega^2 = -g k_1 tan(k_1 h),
/// k_1 h > pi / 2; at k h = 0.8 and 1.5, k_1 h = 2.96 and 2.67, exp(-2 k_1 h) < 0.005).
///
/// The measurement: the free-surface elevation eta(t) at gauges 2, 3 and 4 depths from the
/// paddle's mean face, from the fluid mass in a smooth window in x over the slab's whole
/// width, relative to the rest state (see measureWavemaker). The wave height is the mean
/// crest-to-trough height over the full waves (up-crossing to up-crossing) in a window that
/// opens one period after the front of the wave train, moving at the group velocity c_g, has
/// passed the gauge and closes one period before the front reflected from the far wall can be
/// back: [x / c_g + T, (2 L - x) / c_g - T], x the gauge's and L the far wall's distance from
/// the paddle. Header-only: it only drives a Simulation.

#include "solver/Simulation.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iterator>
#include <stdexcept>
#include <vector>

namespace sph {
namespace validation {

/// Still-water depth h of the wavemaker case, m.
inline constexpr double kWavemakerDepth = 0.2;
/// Gauges at these multiples of h from the paddle's mean face.
inline constexpr double kWavemakerGauges[] = {2.0, 3.0, 4.0};
/// The gauge whose wave height is the result (3 h from the paddle); the others show the
/// damping along the flume and give the measured wavelength.
inline constexpr int kWavemakerMainGauge = 1;

/// The wavenumber k of linear water waves of angular frequency omega in depth h:
/// omega^2 = g k tanh(k h), by Newton's method from Fenton and McKee's (1990) explicit
/// approximation (converged to 1e-14 relative in a few iterations).
inline double waveNumber(double omega, double h, double g) {
    const double k0 = omega * omega / g; // the deep-water wavenumber
    double k = k0 / std::pow(std::tanh(std::pow(k0 * h, 0.75)), 2.0 / 3.0);
    for (int it = 0; it < 50; ++it) {
        const double t = std::tanh(k * h);
        const double f = g * k * t - omega * omega;
        const double df = g * t + g * k * h * (1.0 - t * t);
        const double step = f / df;
        k -= step;
        if (std::abs(step) < 1e-14 * k)
            break;
    }
    return k;
}

/// omega of the wave of wavenumber k in depth h.
inline double waveOmega(double k, double h, double g) {
    return std::sqrt(g * k * std::tanh(k * h));
}

/// The group velocity c_g = (omega / k) (1 + 2 k h / sinh(2 k h)) / 2.
inline double groupVelocity(double k, double h, double g) {
    const double kh2 = 2.0 * k * h;
    return 0.5 * waveOmega(k, h, g) / k * (1.0 + kh2 / std::sinh(kh2));
}

/// Biesel's piston transfer function H / S (Dean and Dalrymple, eq. 6.18).
inline double pistonHeightOverStroke(double kh) {
    return 2.0 * (std::cosh(2.0 * kh) - 1.0) / (std::sinh(2.0 * kh) + 2.0 * kh);
}

/// The n-th evanescent wavenumber k_n (n >= 1) of frequency omega in depth h: the root of
/// omega^2 = -g k_n tan(k_n h) in ((n - 1/2) pi / h, n pi / h), by bisection (to 1e-14 of
/// the bracket; tan is monotone there).
inline double evanescentWaveNumber(double omega, double h, double g, int n) {
    double lo = (n - 0.5) * M_PI / h, hi = n * M_PI / h;
    // f = omega^2 + g k tan(k h) rises from -infinity just above lo to omega^2 > 0 at hi.
    auto f = [&](double k) { return omega * omega + g * k * std::tan(k * h); };
    for (int it = 0; it < 200 && hi - lo > 1e-14 * hi; ++it) {
        const double mid = 0.5 * (lo + hi);
        (f(mid) < 0.0 ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

/// The amplitude of the depth-integrated horizontal volume flux Q(x, t) = int u dz at
/// distance @a x from a piston's mean face, over the paddle's U h (U its velocity amplitude),
/// from linear wavemaker theory with the evanescent modes (Dean and Dalrymple ch. 6): the
/// uniform velocity at the face expanded in the depth eigenfunctions cosh(k (z + h)) and
/// cos(k_n (z + h)) (orthogonal on [-h, 0]), each carried away by its own e^{-i k x} or
/// e^{-k_n x}. 1 at the face (the series converges like 1 / modes there), Biesel's
/// H / S / (k h) from a few depths on (a progressive wave carries Q = c eta). @a modes
/// evanescent modes.
inline double pistonFluxAmplitude(double kh, double x, double h = kWavemakerDepth,
                                  double g = 9.81, int modes = 2000) {
    const double k = kh / h, omega = waveOmega(k, h, g);
    // Mode m's share of the flux at the face: (int m dz)^2 / (int m^2 dz) / h.
    const double ip = std::sinh(kh) / k, ip2 = 0.5 * h + std::sinh(2.0 * kh) / (4.0 * k);
    double re = ip * ip / ip2 / h * std::cos(k * x), im = -ip * ip / ip2 / h * std::sin(k * x);
    for (int n = 1; n <= modes; ++n) {
        const double kn = evanescentWaveNumber(omega, h, g, n);
        const double in = std::sin(kn * h) / kn, in2 = 0.5 * h + std::sin(2.0 * kn * h) / (4.0 * kn);
        re += in * in / in2 / h * std::exp(-kn * x);
    }
    return std::hypot(re, im);
}

/// Distances from the paddle's mean face, in depths h, of the sections at which
/// measureWavemaker records the volume flux (the near field, where the evanescent modes
/// live, then out to the farthest gauge).
inline constexpr double kWavemakerFluxSections[] = {0.1, 0.25, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0};

/// What a wavemaker scene is, beside the Scene itself.
struct WavemakerSetup {
    double depth = kWavemakerDepth; ///< h, m
    double kh = 0.0;                ///< of the paddle's period, from linear theory
    double omega = 0.0;             ///< 2 pi f of the paddle, rad/s
    double stroke = 0.0;            ///< S = 2 x amplitude, m
    double paddleFace = 0.0;        ///< x of the paddle's front face at rest, m
    double length = 0.0;            ///< L: from the paddle's face to the far wall, m
    double endTime = 0.0;           ///< when the last gauge window closes, s
    /// The paddle's amplitude rises over this long (motion.rampTime, s; 0: it starts at
    /// full speed). The gauges' and sections' windows open that much later.
    double ramp = 0.0;
};

/// The wavemaker scene. The paddle's period is the one of the wave with k h = @a kh in depth
/// h = 0.2 m; the stroke is chosen from Biesel so that the wave is @a heightOverDepth h high
/// (0.1: steepness H / lambda of 0.013 at k h = 0.8 and 0.024 at 1.5, Ursell number
/// H lambda^2 / h^3 of 6 and 2: linear waves; a Stokes second-order harmonic moves crest and
/// trough alike, so H itself is linear to second order). The stroke is fixed from theory
/// before anything is measured: it is not a fit.
/// Geometry (x along the flume): the container [0, x_f + L] x [0, 1.5 h] x [0, w],
/// w = @a slabParticles d; the piston a box of thickness max(h/4, 3 d) spanning the
/// container's height and width, its front face at x_f, its back at least one spacing clear
/// of the wall at its leftmost position; water [x_f, x_f + L] x [0, h] x [0, w]. Box faces on
/// the lattice's cell faces. L = 4 h + 2.5 T c_g: the farthest gauge (4 h) still gets a window
/// of 3 T, so at least two full waves whatever their phase. @a speedOfSound 0 means
/// 10 sqrt(g h) (density variations of about 1%). The fluid's other settings are the
/// solver's defaults (viscosity 0.01 Pa s, artificial viscosity 0.05). Frames of 1/100 s.
/// @a rampPeriods > 0: the paddle's amplitude rises over that many periods
/// (motion.rampTime), the windows open that much later and the flume is longer by half the
/// ramp's run at c_g (so that the farthest gauge still gets 3 T). A start at full speed sends
/// a transient of every frequency whose fast part comes back from the far wall into the
/// windows: linear theory's own record, measured this way, reads 0.96 to 1.08 of Biesel at
/// k h = 1.5 without a ramp and 0.98 to 1.02 with two periods of it
/// (bench/solver/linear_wavemaker.py).
inline Scene wavemakerScene(int particlesPerDepth, double kh, float speedOfSound = 0.0f,
                            double heightOverDepth = 0.1, int slabParticles = 4,
                            WavemakerSetup* setup = nullptr, double rampPeriods = 0.0) {
    if (particlesPerDepth < 4 || !(kh > 0.0) || !(heightOverDepth > 0.0) || slabParticles < 1 ||
        !(rampPeriods >= 0.0))
        throw std::invalid_argument("wavemakerScene: bad parameters");
    Scene s;
    s.name = "wavemaker_validation";
    const double h = kWavemakerDepth, g = -s.gravity.y();
    const double d = h / particlesPerDepth;
    s.particleSpacing = static_cast<float>(d);
    s.fluid.speedOfSound =
        speedOfSound > 0.0f ? speedOfSound : static_cast<float>(10.0 * std::sqrt(g * h));
    WavemakerSetup w;
    w.depth = h;
    const double k = kh / h;
    const float frequency = static_cast<float>(waveOmega(k, h, g) / (2.0 * M_PI));
    w.omega = 2.0 * M_PI * static_cast<double>(frequency);
    w.kh = waveNumber(w.omega, h, g) * h;
    const float amplitude = static_cast<float>(0.5 * heightOverDepth * h / pistonHeightOverStroke(kh));
    w.stroke = 2.0 * static_cast<double>(amplitude);
    const double T = 2.0 * M_PI / w.omega, cg = groupVelocity(w.kh / h, h, g);
    w.ramp = rampPeriods * T;
    auto cells = [&](double x) { return std::ceil(x / d - 1e-6) * d; }; // up to a cell face
    const double back = cells(amplitude + d);
    w.paddleFace = back + cells(std::max(0.25 * h, 3.0 * d));
    w.length = cells(4.0 * h + (2.5 * T + 0.5 * w.ramp) * cg);
    const double top = 1.5 * h, width = slabParticles * d;
    const double gauge0 = kWavemakerGauges[0] * h;
    w.endTime = (2.0 * w.length - gauge0) / cg - T;
    s.container = {Vec3(0, 0, 0), Vec3(static_cast<float>(w.paddleFace + w.length),
                                       static_cast<float>(top), static_cast<float>(width))};
    Shape paddle;
    paddle.box = {Vec3(static_cast<float>(back), 0, 0),
                  Vec3(static_cast<float>(w.paddleFace), static_cast<float>(top),
                       static_cast<float>(width))};
    paddle.motion.kind = Motion::Kind::Oscillation;
    paddle.motion.direction = Vec3(1, 0, 0);
    paddle.motion.amplitude = amplitude;
    paddle.motion.frequency = frequency;
    paddle.motion.phaseDegrees = 0.0f;
    paddle.motion.rampTime = static_cast<float>(w.ramp);
    s.obstacles.push_back(paddle);
    FluidBlock b;
    b.shape.box = {Vec3(static_cast<float>(w.paddleFace), 0, 0),
                   Vec3(s.container.max.x(), static_cast<float>(h), static_cast<float>(width))};
    s.fluidBlocks.push_back(b);
    s.time.fps = 100.0;
    s.time.frames = static_cast<int>(std::ceil(w.endTime * s.time.fps));
    if (setup)
        *setup = w;
    return s;
}

/// One gauge's record and what is measured from it.
struct WaveGauge {
    double distance = 0.0;            ///< from the paddle's mean face, m
    std::vector<double> eta;          ///< elevation at each frame, m
    double windowStart = 0.0, windowEnd = 0.0; ///< s
    std::vector<double> upCrossings;  ///< in the window, s
    std::vector<double> heights;      ///< crest to trough of each full wave in the window, m
    double height = 0.0;              ///< mean of `heights`, corrected for the window (below)
    double period = 0.0;              ///< twice the mean spacing of all zero crossings, s
    /// The first harmonic fitted by least squares over the window, eta ~ c0 + c1 t +
    /// a cos(omega t) + b sin(omega t): its height 2 sqrt(a^2 + b^2) (corrected as `height`)
    /// and phase atan2(b, a), rad.
    double fitHeight = 0.0, fitPhase = 0.0;
};

/// The depth-integrated volume flux through one vertical section of the flume.
struct FluxSection {
    double distance = 0.0; ///< from the paddle's mean face, m
    std::vector<double> q; ///< Q = int u dz at each frame, m^2/s (per unit width)
    /// Its first harmonic's amplitude over the paddle's U h (fitted like a gauge's, over
    /// [x / c_g + T, (2 L - x) / c_g - T]), and linear theory's (pistonFluxAmplitude).
    double amplitude = 0.0, theory = 0.0;
    /// The progressive mode's part: P = int u cosh(k (z + h)) dz at each frame, and its
    /// first harmonic over linear theory's. The depth modes are orthogonal, so in linear
    /// potential flow P's amplitude is the same at every distance, the face's uniform U
    /// against the mode, U sinh(k h) / k: where it falls along the flume, the wave is lost
    /// there; where it is low from the face on, the paddle made too little of it.
    std::vector<double> p;
    double progressive = 0.0;
};

struct WavemakerResult {
    WavemakerSetup setup;
    std::vector<double> t;            ///< frame times, s
    std::vector<WaveGauge> gauges;    ///< at kWavemakerGauges h
    std::vector<FluxSection> flux;    ///< at kWavemakerFluxSections h
    double k = 0.0;                   ///< linear theory, 1/m
    double groupVelocity = 0.0;       ///< m/s
    double period = 0.0;              ///< the paddle's, s
    double bieselRatio = 0.0;         ///< H / S
    double bieselHeight = 0.0;        ///< m
    double windowHalfWidth = 0.0;     ///< a of the gauges' cos^2 window, m
    double windowFactor = 1.0;        ///< its response to the wave, F(k a) (divided out)
    /// From the fitted phases of the first and last gauge: k = dphi / dx, 1/m (0 if unknown).
    double measuredK = 0.0;
    /// Spatial decay of the first harmonic's height along the flume: the least-squares line
    /// through ln(fitHeight) at the gauges, ln H = ln H_0 - decayRate x; 1/m.
    double decayRate = 0.0;
    /// H_0 of that line: the height extrapolated back to the paddle's face, as if the
    /// wave decayed exponentially from there (a diagnostic, not the result).
    double extrapolatedHeight = 0.0;
};

/// Least squares over samples (tt, ee), by the normal equations (four unknowns, hundreds of
/// samples; well conditioned): ee ~ c0 + c1 (t - tm) + c2 cos(omega t) + c3 sin(omega t),
/// tm the middle of tt's span; returns c.
inline Eigen::Vector4d fitFirstHarmonic(const std::vector<double>& tt,
                                        const std::vector<double>& ee, double omega) {
    const double tm = 0.5 * (tt.front() + tt.back());
    Eigen::Matrix4d N = Eigen::Matrix4d::Zero();
    Eigen::Vector4d rhs = Eigen::Vector4d::Zero();
    for (std::size_t k = 0; k < tt.size(); ++k) {
        const Eigen::Vector4d row(1.0, tt[k] - tm, std::cos(omega * tt[k]),
                                  std::sin(omega * tt[k]));
        N += row * row.transpose();
        rhs += row * ee[k];
    }
    return N.ldlt().solve(rhs);
}

/// Runs @a sim (a wavemakerScene with @a setup) to setup.endTime (or @a seconds when > 0)
/// and measures the waves; @a onFrame, when given, sees the simulation after every frame.
///
/// eta(x_g, t) = d^3 (N_w(t) - N_w(0)) / (a w), N_w = sum_i cos^2(pi (x_i - x_g) / (2 a)) over
/// the particles with |x_i - x_g| < a, a = h / 4, w the slab's width: the water's volume in a
/// smooth window over the whole slab, relative to the rest state, per unit area. Why this: it
/// is a sum over hundreds of particles that moves continuously as particles cross the window
/// (no surface detection, no kernel deficiency at the free surface; sub-particle heights are
/// resolved, the wave is 1 to 2 spacings high at h/d = 10), and it does not care about the
/// few particles that bounce along the slab's edges (physics.md, "Known weaknesses"). d^3 is
/// a particle's volume at rest density (the fluid is sampled on the lattice of spacing d at
/// rho0); it measures the mass-equivalent elevation, which exceeds the surface's by the
/// column's compression under the crest, at most g h / c_s^2 of eta (1% at c_s = 10 sqrt(g h),
/// 0.5% at 20 m/s). The window's
/// response to a wave cos(k x) is F = sin(k a) / (k a) pi^2 / (pi^2 - (k a)^2) (0.998 at
/// k h = 0.8, 0.991 at 1.5); heights are divided by it.
inline WavemakerResult
measureWavemaker(Simulation& sim, const WavemakerSetup& setup, double seconds = 0.0,
                 const std::function<void(const Simulation&)>& onFrame = {}) {
    const Scene& s = sim.scene();
    const double h = setup.depth, g = -s.gravity.y();
    const double d = s.particleSpacing;
    const double width = s.container.max.z() - s.container.min.z();
    const double end = seconds > 0.0 ? seconds : setup.endTime;
    WavemakerResult r;
    r.setup = setup;
    r.k = setup.kh / h;
    r.groupVelocity = groupVelocity(r.k, h, g);
    r.period = 2.0 * M_PI / setup.omega;
    r.bieselRatio = pistonHeightOverStroke(setup.kh);
    r.bieselHeight = r.bieselRatio * setup.stroke;
    const double a = 0.25 * h;
    r.windowHalfWidth = a;
    const double ka = r.k * a;
    r.windowFactor = std::sin(ka) / ka * M_PI * M_PI / (M_PI * M_PI - ka * ka);
    const std::size_t nGauges = std::size(kWavemakerGauges);
    std::vector<double> gx(nGauges), rest(nGauges);
    r.gauges.resize(nGauges);
    for (std::size_t g0 = 0; g0 < nGauges; ++g0) {
        r.gauges[g0].distance = kWavemakerGauges[g0] * h;
        gx[g0] = setup.paddleFace + r.gauges[g0].distance;
    }
    auto volumes = [&](std::vector<double>& out) {
        std::fill(out.begin(), out.end(), 0.0);
        for (const Vec3& x : sim.fluid().x)
            for (std::size_t i = 0; i < nGauges; ++i) {
                const double u = (static_cast<double>(x.x()) - gx[i]) / a;
                if (std::abs(u) < 1.0) {
                    const double c = std::cos(0.5 * M_PI * u);
                    out[i] += c * c;
                }
            }
        for (double& v : out)
            v *= d * d * d / (a * width);
    };
    volumes(rest);
    // The flux through a section: the particles within d/2 of it, each u_x d^3 over the
    // section's thickness d and the slab's width.
    r.flux.resize(std::size(kWavemakerFluxSections));
    for (std::size_t j = 0; j < r.flux.size(); ++j) {
        r.flux[j].distance = kWavemakerFluxSections[j] * h;
        r.flux[j].theory = pistonFluxAmplitude(setup.kh, r.flux[j].distance, h, g);
    }
    const double wavenumber = setup.kh / h;
    auto fluxes = [&]() {
        std::vector<double> q(r.flux.size(), 0.0), pm(r.flux.size(), 0.0);
        const FluidParticles& f = sim.fluid();
        for (std::size_t i = 0; i < f.x.size(); ++i) {
            const double x = static_cast<double>(f.x[i].x()) - setup.paddleFace;
            for (std::size_t j = 0; j < q.size(); ++j)
                if (std::abs(x - r.flux[j].distance) < 0.5 * d) {
                    const double u = static_cast<double>(f.v[i].x());
                    q[j] += u;
                    pm[j] += u * std::cosh(wavenumber * static_cast<double>(f.x[i].y()));
                }
        }
        for (std::size_t j = 0; j < q.size(); ++j) {
            r.flux[j].q.push_back(q[j] * d * d / width);
            r.flux[j].p.push_back(pm[j] * d * d / width);
        }
    };
    std::vector<double> now(nGauges);
    r.t.push_back(sim.time());
    for (std::size_t i = 0; i < nGauges; ++i)
        r.gauges[i].eta.push_back(0.0);
    fluxes();
    while (sim.time() < end - 1e-9) {
        sim.advanceFrame();
        if (onFrame)
            onFrame(sim);
        volumes(now);
        r.t.push_back(sim.time());
        for (std::size_t i = 0; i < nGauges; ++i)
            r.gauges[i].eta.push_back(now[i] - rest[i]);
        fluxes();
    }
    const double T = r.period, cg = r.groupVelocity, L = setup.length;
    // The window at distance x: from one period after the train's front (and the ramp) has
    // passed to one period before the front reflected from the far wall can be back.
    auto windowStart = [&](double x) { return x / cg + T + setup.ramp; };
    auto windowEnd = [&](double x) { return std::min((2.0 * L - x) / cg - T, r.t.back()); };
    for (WaveGauge& G : r.gauges) {
        G.windowStart = windowStart(G.distance);
        G.windowEnd = windowEnd(G.distance);
        // Samples in the window, the elevation's linear trend over it removed (the mean level
        // may drift slowly: set-down, return flow), so crossings are of the oscillation.
        std::vector<double> tt, ee;
        for (std::size_t k = 0; k < r.t.size(); ++k)
            if (r.t[k] >= G.windowStart && r.t[k] <= G.windowEnd) {
                tt.push_back(r.t[k]);
                ee.push_back(G.eta[k]);
            }
        if (tt.size() < 8)
            continue;
        const double tm = 0.5 * (tt.front() + tt.back());
        const Eigen::Vector4d c = fitFirstHarmonic(tt, ee, setup.omega);
        G.fitHeight = 2.0 * std::hypot(c(2), c(3)) / r.windowFactor;
        G.fitPhase = std::atan2(c(3), c(2));
        for (std::size_t k = 0; k < tt.size(); ++k)
            ee[k] -= c(0) + c(1) * (tt[k] - tm);
        // Zero crossings, interpolated linearly between frames.
        std::vector<double> crossings;
        std::vector<std::size_t> upIndex; // index of the sample after each up-crossing
        for (std::size_t k = 1; k < tt.size(); ++k) {
            if ((ee[k - 1] < 0.0) != (ee[k] < 0.0)) {
                const double tc = tt[k - 1] + (tt[k] - tt[k - 1]) * (-ee[k - 1]) / (ee[k] - ee[k - 1]);
                crossings.push_back(tc);
                if (ee[k] >= 0.0) {
                    G.upCrossings.push_back(tc);
                    upIndex.push_back(k);
                }
            }
        }
        if (crossings.size() > 1)
            G.period = 2.0 * (crossings.back() - crossings.front()) /
                       static_cast<double>(crossings.size() - 1);
        // Extremes refined by the parabola through the sample and its neighbours.
        auto extreme = [&](std::size_t k) {
            if (k == 0 || k + 1 >= ee.size())
                return ee[k];
            const double y0 = ee[k - 1], y1 = ee[k], y2 = ee[k + 1];
            const double den = y0 - 2.0 * y1 + y2;
            if (den == 0.0)
                return y1;
            return y1 - 0.125 * (y2 - y0) * (y2 - y0) / den;
        };
        for (std::size_t w = 0; w + 1 < upIndex.size(); ++w) {
            std::size_t hi = upIndex[w], lo = upIndex[w];
            for (std::size_t k = upIndex[w]; k < upIndex[w + 1]; ++k) {
                if (ee[k] > ee[hi]) hi = k;
                if (ee[k] < ee[lo]) lo = k;
            }
            G.heights.push_back((extreme(hi) - extreme(lo)) / r.windowFactor);
        }
        if (!G.heights.empty()) {
            double sum = 0.0;
            for (double v : G.heights)
                sum += v;
            G.height = sum / static_cast<double>(G.heights.size());
        }
    }
    const double paddleFlux = 0.5 * setup.stroke * setup.omega * h; // U h
    for (FluxSection& F : r.flux) {
        const double from = windowStart(F.distance), to = windowEnd(F.distance);
        std::vector<double> tt, qq, pp;
        for (std::size_t k = 0; k < r.t.size(); ++k)
            if (r.t[k] >= from && r.t[k] <= to) {
                tt.push_back(r.t[k]);
                qq.push_back(F.q[k]);
                pp.push_back(F.p[k]);
            }
        if (tt.size() < 8)
            continue;
        const Eigen::Vector4d c = fitFirstHarmonic(tt, qq, setup.omega);
        F.amplitude = std::hypot(c(2), c(3)) / paddleFlux;
        const Eigen::Vector4d cp = fitFirstHarmonic(tt, pp, setup.omega);
        F.progressive = std::hypot(cp(2), cp(3)) /
                        (0.5 * setup.stroke * setup.omega * std::sinh(setup.kh) / wavenumber);
    }
    const WaveGauge &first = r.gauges.front(), &last = r.gauges.back();
    const double dx = last.distance - first.distance;
    if (first.fitHeight > 0.0 && last.fitHeight > 0.0) {
        double sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0, n = 0.0;
        for (const WaveGauge& G : r.gauges)
            if (G.fitHeight > 0.0) {
                const double y = std::log(G.fitHeight);
                sx += G.distance; sy += y; sxx += G.distance * G.distance; sxy += G.distance * y;
                n += 1.0;
            }
        const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
        r.decayRate = -slope;
        r.extrapolatedHeight = std::exp((sy - slope * sx) / n);
        // The phase falls by k dx from the first gauge to the last (a wave cos(k x - omega t)
        // fitted as a cos(omega t) + b sin(omega t) has phase atan2(b, a) = k x).
        double dphi = last.fitPhase - first.fitPhase;
        while (dphi < 0.0)
            dphi += 2.0 * M_PI;
        while (dphi >= 2.0 * M_PI)
            dphi -= 2.0 * M_PI;
        r.measuredK = dphi / dx;
    }
    return r;
}

} // namespace validation
} // namespace sph
