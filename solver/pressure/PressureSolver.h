#pragma once
/// @file PressureSolver.h
/// The pressure stage of the step, pluggable. Simulation::step() is the skeleton that every
/// solver shares (seed section 4.1, after Jet's onAdvanceTimeStep):
///
///   beginStep()                  the solver's own velocity correction (DFSPH: divergence)
///   non-pressure forces          a = sum of the force models (forces/Force.h)
///   addAccelerations()           the pressure accelerations (WCSPH: eq. 11)
///   timeStep()                   the sub-step length, then clipped to land on the frame
///   v += dt a                    symplectic Euler (eqs. 13 to 15) ...
///   advance()                    the solver's own per-particle state over dt
///   x += dt v                    ... then collisions, sources, sinks
///   neighbours, findDensities()  each particle's density (eq. 8 or its own) and pressure
///
/// A solver keeps what must live across sub-steps in the fluid's field registry
/// (ParticleFields.h), never in arrays of its own: the sort permutes it and the restart state
/// writes it. Solvers are created from the scene in Registry.cc.

#include "../StepContext.h"

#include <cstdint>
#include <memory>
#include <string>

namespace sph {

struct Scene;

/// What an iterative solver has done since it was created (statistics; zero for WCSPH).
struct SolverCounters {
    std::uint64_t pressureSolves = 0, pressureIterations = 0;
    std::uint64_t divergenceSolves = 0, divergenceIterations = 0;
    std::uint64_t unconverged = 0; ///< solves that stopped at their iteration limit

    double meanPressureIterations() const {
        return pressureSolves ? double(pressureIterations) / pressureSolves : 0.0;
    }
    double meanDivergenceIterations() const {
        return divergenceSolves ? double(divergenceIterations) / divergenceSolves : 0.0;
    }
};

class PressureSolver {
public:
    virtual ~PressureSolver() = default;
    /// "pressure/<model>", e.g. "pressure/wcsph".
    virtual std::string name() const = 0;
    /// After the neighbour search of new positions (also after construction and restore):
    /// each particle's density into ctx.fluid.rho (by sumDensities() of Density.h, or as
    /// the solver carries it) and what the solver derives from it, e.g. its pressure.
    virtual void findDensities(StepContext& ctx) = 0;
    /// At the start of a sub-step, at the positions of the last findDensities() and before
    /// the non-pressure forces: may correct ctx.fluid.v (DFSPH's divergence solve).
    virtual void beginStep(StepContext& ctx) {}
    /// Adds the pressure accelerations to ctx.fluid.a.
    virtual void addAccelerations(StepContext& ctx) = 0;
    /// Advances what the solver carries (ctx.fluid.carried) over a sub-step of length @a dt,
    /// called with the new velocities at the old positions (what moves the particles).
    virtual void advance(StepContext& ctx, double dt) {}
    /// After the owned particles moved by dt v (before the collisions): may set the
    /// velocities they end the sub-step with (DFSPH's position correction moves them by
    /// more than the velocity they keep).
    virtual void endMove(StepContext& ctx) {}
    /// The sub-step length for the accelerations in ctx.fluid.a (the largest |a| is
    /// @a maxAcceleration), at most @a maxDt.
    virtual double timeStep(const StepContext& ctx, float maxAcceleration, double maxDt) const = 0;
    /// Whether its passes need the halo particles' own neighbour lists (on several
    /// processes, Slabs.h); without, only the owned particles get lists.
    virtual bool needsHaloNeighbours() const { return false; }
    /// Empty when it runs on several processes as on one; else why not (an error message,
    /// naming the scene key), and the Simulation refuses to run distributed.
    virtual std::string notDistributable() const { return {}; }
    /// Iterations and solves so far.
    virtual SolverCounters counters() const { return {}; }
};

using PressureSolverPtr = std::unique_ptr<PressureSolver>;

/// The scene's pressure solver; it may register fields in @a fluid.
PressureSolverPtr makePressureSolver(const Scene& scene, FluidParticles& fluid);

} // namespace sph
