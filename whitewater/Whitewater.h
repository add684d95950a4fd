#pragma once
/// @file Whitewater.h
/// Secondary spray, foam and bubble particles from a fluid's frames (Ihmsen, Akinci, Akinci
/// and Teschner 2012, "Unified spray, foam and bubbles for particle-based fluids").
///
/// For each fluid particle i and its neighbours j within h (weights W(r) = 1 - r / h):
/// - trapped air: I_ta = sum_j |v_ij| (1 - v^_ij . x^_ij) W(x_ij), v_ij = v_i - v_j,
///   x_ij = x_i - x_j (large where particles rush towards each other: impacts, plunging);
/// - wave crests: kappa_i = sum_{j: x^_ji . n_i < 0} (1 - n_i . n_j) W(x_ij) on the free
///   surface (n the unit surface normal, from the neighbours' mean offset), and 0 unless
///   v^_i . n_i >= crestAlignment (a crest moving outwards);
/// - kinetic energy per unit mass: E_i = |v_i|^2 / 2.
/// Each is mapped to [0, 1] by Phi(I, lo, hi) = (min(I, hi) - min(I, lo)) / (hi - lo), and
/// particle i emits floor(Phi_k (k_ta Phi_ta + k_wc Phi_wc) dt + xi) diffuse particles in a
/// step of dt, xi uniform in [0, 1), in a cylinder of radius emitRadius around x_i along
/// v_i of height |v_i| dt. A diffuse particle is spray with fewer than sprayBelow fluid
/// neighbours within h (ballistic under gravity), a bubble with more than bubbleAbove
/// (buoyancy and drag towards the fluid's velocity), foam between (carried by the fluid,
/// aged, removed at the end of its lifetime).
///
/// Deterministic: random numbers are hashes of (seed, fluid particle id, step, draw), new
/// particles are numbered in fluid-id order, and every sum runs over neighbours in a fixed
/// order, so the thread count changes nothing. The wave-crest sum runs over surface
/// neighbours only (an interior neighbour has no normal).

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace sph::whitewater {

/// Bad settings or input; the message names what is wrong.
class WhitewaterError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// A frame's fluid particles, borrowed (xyz-interleaved floats), in a fixed order.
struct Fluid {
    std::size_t count = 0;
    const float* positions = nullptr;  ///< 3 * count, m
    const float* velocities = nullptr; ///< 3 * count, m/s
    const std::uint32_t* ids = nullptr; ///< count stable ids
};

/// A potential's clamping range [lo, hi] (Phi above).
struct Clamp {
    float lo = 0.0f;
    float hi = 1.0f;
};

enum class Kind : std::uint8_t { Spray = 0, Foam = 1, Bubble = 2 };

struct Settings {
    float supportRadius = 0.04f; ///< h, m: the fluid's kernel support (frame metadata)
    /// Clamping ranges: I_ta in m/s, kappa dimensionless, E in J/kg. Ihmsen et al. used
    /// 5-20, 2-8 and 5-50 for their scenes of tens of metres; these defaults are for tanks of
    /// a metre or less, where speeds are 1 to 5 m/s (docs/surfacing.md, "Whitewater").
    Clamp trappedAir{2.0f, 8.0f};
    Clamp waveCrest{1.0f, 4.0f};
    Clamp kineticEnergy{0.5f, 5.0f};
    float trappedAirRate = 100.0f; ///< k_ta, diffuse particles per second at Phi = 1
    float waveCrestRate = 100.0f;  ///< k_wc
    float crestAlignment = 0.6f;   ///< least v^ . n of a wave crest
    /// A fluid particle is on the free surface (has a normal) when its neighbours' mean
    /// offset exceeds this fraction of h.
    float surfaceThreshold = 0.1f;
    float emitRadius = 0.01f; ///< r_V, m (about half a spacing)
    int sprayBelow = 6;       ///< fewer fluid neighbours: spray
    int bubbleAbove = 20;     ///< more: a bubble
    float foamLifetime = 2.0f; ///< s; each foam particle lives 0.5 to 1 times this
    float buoyancy = 2.0f;    ///< k_b: a bubble accelerates by -k_b g
    float drag = 0.5f;        ///< k_d in [0, 1]: a bubble's share of the fluid's velocity per step
    float gravity[3] = {0.0f, -9.81f, 0.0f};
    /// Particles outside [lo, hi] are removed (m).
    float boundsLo[3] = {-1e30f, -1e30f, -1e30f};
    float boundsHi[3] = {1e30f, 1e30f, 1e30f};
    std::uint64_t seed = 1;
};

/// Throws WhitewaterError naming the first bad field.
void validate(const Settings& s);

/// Phi(I, lo, hi) above.
float clampPotential(float value, const Clamp& c);

/// The three potentials of every fluid particle, in the fluid's order.
struct Potentials {
    std::vector<float> trappedAir;
    std::vector<float> waveCrest;
    std::vector<float> kineticEnergy;
};
Potentials potentials(const Fluid& fluid, const Settings& s);

/// The diffuse particles, structure of arrays, in a fixed order.
struct Diffuse {
    std::vector<float> positions;  ///< 3 each
    std::vector<float> velocities; ///< 3 each
    std::vector<std::uint64_t> ids;
    std::vector<Kind> kinds;
    std::vector<float> life; ///< s left (foam); spray and bubbles keep theirs
    std::size_t size() const { return ids.size(); }
};

/// Counts of one step.
struct StepCounts {
    std::size_t generated = 0;
    std::size_t removed = 0;
    std::size_t spray = 0, foam = 0, bubbles = 0;
};

/// The diffuse particles of a run, frame by frame.
class Simulator {
public:
    explicit Simulator(const Settings& s);

    /// One frame: moves the particles through @a dt (s) with the fluid of the previous
    /// frame (nothing on the first call), classifies them against @a fluid, removes
    /// expired foam and particles out of bounds, then emits from @a fluid's potentials for
    /// a step of @a dt. @a step numbers the frame (the random numbers' key).
    StepCounts advance(const Fluid& fluid, double dt, std::uint64_t step);

    const Diffuse& particles() const { return mParticles; }
    /// Particles outside [lo, hi] (3 each, m) are removed from the next advance() on.
    void setBounds(const float* lo, const float* hi);
    std::uint64_t nextId() const { return mNextId; }

private:
    Settings mS;
    Diffuse mParticles;
    std::uint64_t mNextId = 0;
    std::vector<float> mPrevX, mPrevV; ///< the previous frame's fluid (copied)
    std::vector<std::uint32_t> mPrevIds;
};

/// A uniform number in [0, 1) from (seed, a, b, c): SplitMix64 of their mix.
double hashUniform(std::uint64_t seed, std::uint64_t a, std::uint64_t b, std::uint64_t c);

/// Writes @a p as a binary little-endian PLY point cloud (x y z, vx vy vz as float, kind as
/// uchar 0 spray 1 foam 2 bubble, id as uint), atomically (a temporary file renamed over
/// @a path). Throws WhitewaterError naming the path on failure.
void writePointCloud(const std::string& path, const Diffuse& p);

} // namespace sph::whitewater
