#pragma once
/// @file Flow.h
/// Inflow and outflow: the scene's sources emit fluid particles, its sinks and open container
/// faces remove them. Everything here is a function of the scene and the time, so a run that
/// is restored from a frame's state emits and removes exactly what the uninterrupted one does
/// (docs/physics.md, "Inflow and outflow").

#include "ParticleSet.h"
#include "Scene.h"

#include <geometry/SolidFwd.h>

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

namespace sph {

/// A nozzle's frame: `normal` is the source's direction, `u` and `w` span its plane (`u`
/// along a rectangle's width). Without a width direction, `u` is the unit vector of the plane
/// closest to the coordinate axis least aligned with the normal.
struct NozzleFrame {
    Vec3 normal, u, w;
};
NozzleFrame nozzleFrame(const Source& source);

/// The nozzle's lattice (spacing @a d in its plane) as points in the scene, in a fixed order:
/// a disc's points (i d, j d) within the radius (the centre always), a rectangle's
/// round(width / d) by round(height / d) points (at least one each way) centred on it.
std::vector<Vec3> nozzlePoints(const Source& source, float d);

/// The speed of the emitted fluid: `speed`, or the flow rate over the nozzle lattice's area
/// (its point count times d^2), so that the emitted volume (d^3 a particle) is the flow rate
/// times the time.
double emissionSpeed(const Source& source, float d);

/// How many layers the source has emitted by time @a t: layer k enters at
/// t_k = start + (k + 1/2) d / speed, if t_k < end (so the emitted volume is the flow rate
/// times the time to within half a layer).
long long layersEmitted(const Source& source, float d, double t);

/// An upper bound on the particles the scene's sources emit in @a duration seconds.
double estimateEmittedParticles(const Scene& scene, double duration);

/// The scene's sources, sinks and open faces, applied to the fluid between sub-steps.
class ParticleFlow {
public:
    explicit ParticleFlow(const Scene& scene);

    /// Whether the scene has any source, sink or open face.
    bool active() const { return mActive; }

    /// Removes the particles beyond an open face of the container or inside a sink that is
    /// active at time @a t (a box sink's faces included: particles held on the container's
    /// walls where a sink touches them go too), keeping the order of the others. Only x, v and id are kept;
    /// every other array is resized. Returns how many were removed.
    std::size_t remove(FluidParticles& fluid, double t) const;

    /// Whether a source emits a layer after @a before up to @a after.
    bool emits(double before, double after) const;

    /// Appends the layers that the sources emit after @a before up to @a after, where the
    /// emission has carried them by @a after, with new ids from @a nextId on. A lattice point
    /// closer than 3/4 of a spacing to a fluid particle, closer than half a spacing to a
    /// closed container face or to one of @a obstacles (as the initial fluid), outside the
    /// container or inside a sink active at @a after is skipped. Returns how many were added.
    /// @throw std::overflow_error when the ids would run out (2^32 particles emitted).
    /// On several processes (Slabs.h) each holds part of the fluid: @a combine gets, per
    /// nozzle, the lattice points this process's particles block (1) and must leave those the
    /// whole fluid's block; only the process with @a append adds the particles, every one
    /// counts them and advances @a nextId alike.
    std::size_t emit(FluidParticles& fluid, double before, double after,
                     const std::vector<geometry::SolidPtr>& obstacles, std::uint32_t& nextId,
                     const std::function<void(std::vector<std::uint64_t>&)>& combine = {},
                     bool append = true) const;

private:
    struct Nozzle {
        Source source;
        std::vector<Vec3> points;
        Vec3 velocity;
        double perLayer; ///< s between layers, d / speed
    };
    struct Drain {
        geometry::SolidPtr solid;
        Box bounds;
        bool box;   ///< a box takes what is on its faces too (the container's walls)
        float start, end;
    };
    Box mContainer;
    std::array<bool, 6> mOpen;
    float mSpacing;
    bool mActive;
    std::vector<Nozzle> mNozzles;
    std::vector<Drain> mSinks;
};

} // namespace sph
