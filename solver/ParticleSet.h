#pragma once
/// @file ParticleSet.h
/// Structure-of-arrays particle storage for the fluid and the static boundary.

#include "ParticleFields.h"
#include "Scene.h"

#include <cstdint>
#include <vector>

namespace sph {

/// The fluid: all particles have the same mass. Arrays are kept in neighbour-grid cell
/// order (re-sorted every sub-step for cache locality); `id` is the stable identity.
/// x, v, id and the `carried` fields live across sub-steps (the sort permutes them, the
/// restart state holds them); a, rho, p and n are recomputed every sub-step.
struct FluidParticles {
    std::vector<Vec3> x;           ///< position, m
    std::vector<Vec3> v;           ///< velocity, m/s
    std::vector<Vec3> a;           ///< acceleration of the current sub-step, m/s^2
    std::vector<float> rho;        ///< density, kg/m^3
    std::vector<float> p;          ///< pressure, Pa
    std::vector<Vec3> n;           ///< Akinci 2013 surface normal (eq. 18), dimensionless
    std::vector<std::uint32_t> id; ///< stable particle id, 0 .. size-1 at creation
    ParticleFields carried;        ///< what models keep across sub-steps, by name

    std::size_t size() const { return x.size(); }

    /// Resizes every per-particle array to `count`.
    void resize(std::size_t count) {
        x.resize(count);
        v.resize(count);
        a.resize(count);
        rho.resize(count);
        p.resize(count);
        n.resize(count);
        id.resize(count);
        carried.resize(count);
    }
};

/// Boundary particles (walls and obstacles), after Akinci et al. 2012: each carries
/// psi = rho0 * V_b, its mass-like contribution to the fluid density (eq. 8 with m_j -> psi).
/// A moving obstacle's particles move with it: v and a are those of the obstacle's point
/// there (zero for the container and still obstacles).
struct BoundaryParticles {
    std::vector<Vec3> x;   ///< position, m
    std::vector<Vec3> v;   ///< velocity, m/s
    std::vector<Vec3> a;   ///< acceleration, m/s^2
    std::vector<float> psi;
    /// The unit normal of the one container face the particle stands for, or zero where it
    /// stands for no single face (the container's edges and corners) and for every
    /// obstacle's particle (they keep their whole gradients): boundaryNormals().
    std::vector<Vec3> n;
    std::size_t size() const { return x.size(); }
};

} // namespace sph
