#pragma once
/// @file Simulation.h
/// SPH with boundary particles (seed section 2), advanced one display frame at a time in
/// adaptive sub-steps. step() is the skeleton every pressure solver shares
/// (pressure/PressureSolver.h; today the weakly compressible one). See docs/physics.md for the
/// model and its choices.
/// Obstacles may move (Scene.h, Motion): their boundary particles are placed from their body
/// frame at every sub-step's time and sorted again, so the state of a run is the fluid alone.

#include "Flow.h"
#include "Kernels.h"
#include "NeighborGrid.h"
#include "ParticleSet.h"
#include "Scene.h"
#include "SimulationState.h"
#include "Slabs.h"
#include "forces/Force.h"
#include "pressure/PressureSolver.h"

#include <geometry/RigidMotion.h>

#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

namespace sph {

/// Thrown when the simulation becomes unstable (NaN, runaway density error).
class SimulationError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// Statistics of one frame (written per frame to <stem>.stats.jsonl by sph_sim).
struct FrameStats {
    int frame = 0;                 ///< 1-based number of the frame just completed
    double time = 0.0;             ///< simulated time at its end, s
    int substeps = 0;
    double minTimeStep = 0.0, maxTimeStep = 0.0; ///< s
    float maxDensityError = 0.0f;  ///< max over sub-steps and particles of (rho - rho0) / rho0
    float meanDensityError = 0.0f; ///< mean of max(rho - rho0, 0) / rho0 at the frame's end
    double kineticEnergy = 0.0;    ///< sum m |v|^2 / 2 at the frame's end, J
    float maxSpeed = 0.0f;         ///< m/s
    std::size_t emitted = 0;       ///< particles the sources added during the frame
    std::size_t removed = 0;       ///< particles sinks and open faces took during the frame
    /// Iterative pressure solvers (DFSPH): solves and iterations during the frame, and the
    /// solves that stopped at their iteration limit; all 0 for WCSPH.
    std::uint64_t pressureSolves = 0, pressureIterations = 0, divergenceIterations = 0;
    std::uint64_t unconvergedSolves = 0;
    double wallSeconds = 0.0;
};

class Simulation {
public:
    /// Samples the scene's fluid and boundaries; throws std::invalid_argument for a scene
    /// without fluid particles.
    /// With @a processes of several (mpirun), each process runs its slab of the fluid
    /// (Slabs.h) and every call below but the accessors is collective; the frames are the same
    /// bits whatever their number.
    explicit Simulation(const Scene& scene, const cluster::Processes* processes = nullptr);

    /// What settle() did: its sub-steps and the fastest particle when it was let go.
    struct SettleStats {
        int substeps = 0;
        float maxSpeed = 0.0f; ///< m/s, before the velocities were set to zero
    };
    /// Dynamic relaxation before the first frame (time.settle, time.settleDamping): the
    /// fluid runs for time.settle seconds with every velocity damped by
    /// exp(-dt / time.settleDamping) each sub-step, the obstacles still where they are at
    /// t = 0 and no source, sink or open face exchanging particles; then every velocity is
    /// zero and the time and frame are 0 again, so frame 1 starts at rest from the
    /// positions (and pressures) the discrete model balances. Nothing when time.settle is
    /// 0. Called once, before the first advanceFrame() of a run that is not restored.
    SettleStats settle();

    /// Advances to the next frame time (frame + 1) / fps exactly.
    FrameStats advanceFrame();

    /// One sub-step of at most `maxDt` (the rule of TimeStep.h may shorten it); returns
    /// the step taken. Exposed for tests.
    double step(double maxDt);

    const Scene& scene() const { return mScene; }
    /// This process's particles (alone: all of them; see ownedParticles()).
    const FluidParticles& fluid() const { return mFluid; }
    /// The whole fluid as of the last advanceFrame(), in the order it has alone (x, v, rho,
    /// id): fluid() alone; on several processes, gathered on the first one (empty elsewhere).
    const FluidParticles& output() const { return mSlabs ? mOutput : mFluid; }

    /// On several processes, this process's share of a frame's leaves: its slab of the axis,
    /// [from, to) (the first slab from -infinity, the last to +infinity, so that the slabs
    /// cover it), and the particles of the whole fluid, as of the last advanceFrame() and in
    /// its order, within @a below under and @a above over it (volume::shareReach()).
    /// Alone: axis -1 and no particles (output() is the whole fluid).
    struct OutputShare {
        int axis = -1;
        double from = -std::numeric_limits<double>::infinity();
        double to = std::numeric_limits<double>::infinity();
        FluidParticles particles;
    };
    /// Collective: every process calls it after the same advanceFrame(), with the same reach.
    OutputShare outputShare(double below, double above) const;
    /// The fluid particles of the whole run (all processes).
    std::size_t particleCount() const { return mSlabs ? mSlabs->total() : mFluid.size(); }
    const BoundaryParticles& boundary() const { return mBoundary; }
    float particleMass() const { return mMass; }
    float supportRadius() const { return mKernels.h(); }
    double time() const { return mTime; }
    int frame() const { return mFrame; }
    /// The state to continue from (see SimulationState.h): restoring it into a Simulation of
    /// the same scene continues bit-identically, on any number of processes. On several, it
    /// is gathered on the first one (empty elsewhere).
    SimulationState state() const;

    /// Continues from @a state, taken from a Simulation of the same scene (on several
    /// processes, each passes the whole state and keeps its slab of it).
    /// @throw std::invalid_argument when it cannot belong to this scene (another particle
    ///        count where the scene's cannot change, repeated ids or ids from nextId on,
    ///        non-finite values).
    void restore(const SimulationState& state);

    /// Whether any obstacle moves.
    bool obstaclesMove() const { return mBoundaryMoves; }
    /// Where each obstacle's motion has carried it at time(), in the scene's order (the
    /// identity for a still one).
    std::vector<geometry::Pose> obstaclePoses() const;

    /// Names of the active force models, in the order they are applied.
    std::vector<std::string> forceNames() const;
    /// The pressure solver's name, e.g. "pressure/wcsph".
    std::string pressureSolverName() const { return mPressure->name(); }
    /// The pressure solver's iterations and solves so far.
    SolverCounters pressureCounters() const { return mPressure->counters(); }

    /// Recomputes neighbours, densities and pressures for the current positions (what the
    /// next sub-step starts with). Exposed for tests and diagnostics.
    void updateDensities();

    /// Mass that makes a particle in an infinite cubic lattice of spacing d have density
    /// rho0 under the density kernel: m = rho0 / sum_j W(x_j).
    static float latticeMass(float rho0, float spacing, const Kernels& kernels);

private:
    StepContext context();
    void findNeighbors();
    /// The non-pressure forces, then the pressure solver's accelerations; sets mMaxAcceleration.
    void computeAccelerations(StepContext& ctx);
    /// Places the moving obstacles' boundary particles at time @a t (positions, velocities,
    /// accelerations) and sorts the boundary again; nothing when no obstacle moves.
    void placeBoundary(double t);
    /// Sorts the boundary particles @a x (with their velocities, accelerations, psi and wall
    /// normals, in the sampler's order) into the boundary grid's order as mBoundary.
    void storeBoundary(const std::vector<Vec3>& x, const std::vector<Vec3>& v,
                       const std::vector<Vec3>& a, const std::vector<float>& psi,
                       const std::vector<Vec3>& normal);
    /// Puts particles that got into a solid back on its surface, the obstacles where they
    /// are at time @a t.
    void resolveCollisions(double t);
    /// The obstacles where they are at time @a t, in the scene's order.
    std::vector<geometry::SolidPtr> obstaclesAt(double t) const;
    /// Removes what the sinks and open faces take at @a after and adds what the sources emit
    /// after @a before up to @a after; returns whether anything changed.
    bool exchangeParticles(double before, double after);
    void checkStability(const char* where);
    /// The owned particles' index range (all of them alone).
    std::size_t ownBegin() const { return mPartition.begin(); }
    std::size_t ownEnd() const { return mPartition.end(mFluid.size()); }
    /// The largest of every process's @a value (itself alone).
    float largest(float value) const { return mPartition.max(value); }

    Scene mScene;
    std::unique_ptr<Slabs> mSlabs; ///< on several processes
    Partition mPartition;          ///< what the passes see of them (all of the fluid alone)
    FluidParticles mOutput;        ///< output() on several processes
    Kernels mKernels;
    float mMass;
    FluidParticles mFluid;
    BoundaryParticles mBoundary;
    NeighborGrid mGrid;
    NeighborGrid mBoundaryGrid;
    NeighborLists mFluidNeighbors, mBoundaryNeighbors;
    std::vector<ForcePtr> mForces;
    PressureSolverPtr mPressure;
    std::vector<geometry::SolidPtr> mObstacles; ///< the scene's obstacles' bodies, in its order
    std::vector<geometry::RigidMotion> mMotions; ///< of each obstacle
    ParticleFlow mFlow;            ///< sources, sinks and open faces
    std::uint32_t mNextId = 0;     ///< the id the next emitted particle gets
    std::size_t mEmitted = 0, mRemoved = 0; ///< during the frame being computed
    /// The time the frame being computed ends at (infinite outside advanceFrame): emission
    /// stops there even when the last sub-step overshoots it by rounding.
    double mFrameEnd = std::numeric_limits<double>::infinity();
    bool mBoundaryMoves = false;
    /// With moving obstacles, the boundary in the sampler's order: positions (a moving
    /// obstacle's in its body frame), the obstacle of each (-1: the container), psi and the
    /// wall normal (the container's; obstacles have none, boundaryNormals()).
    std::vector<Vec3> mBoundaryBody;
    std::vector<int> mBoundaryObstacle;
    std::vector<float> mBoundaryPsi;
    std::vector<Vec3> mBoundaryNormal;
    double mBoundaryTime = -1.0; ///< the time the boundary was last placed at
    bool mBoundaryStill = false; ///< whether it was placed still (while settling)
    bool mSettling = false;      ///< within settle()
    /// placeBoundary()'s buffers, kept to spare the allocations (and page faults) each step.
    struct {
        std::vector<Vec3> x, v, a;
        std::vector<std::uint32_t> order;
    } mPlaced;
    std::vector<std::uint32_t> mOrder;
    std::vector<float> mScratch; ///< for permuting the carried fields
    double mTime = 0.0;
    int mFrame = 0;
    float mStepMaxDensityError = 0.0f;
    float mMaxAcceleration = 0.0f;
    std::size_t mEscaped = 0; ///< particles put back from beyond the wall layers (checked)
};

} // namespace sph
