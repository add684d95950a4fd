#include "Simulation.h"

#include "Sampling.h"
#include "Shapes.h"
#include "TimeStep.h"

#include <geometry/PosedSolid.h>

#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

namespace sph {
namespace {

/// The longest axis of the container: the neighbour grid's slowest, across which the fluid is
/// split among processes (the most layers to balance them with).
int slabAxis(const Scene& scene) {
    const Vec3 extent = scene.container.max - scene.container.min;
    int axis = 2;
    for (int a = 1; a >= 0; --a)
        if (extent[a] > extent[axis]) axis = a;
    return axis;
}

Box gridDomain(const Scene& scene) {
    const float margin = (boundaryLayers(scene) + 1) * scene.particleSpacing;
    return {scene.container.min - Vec3::Constant(margin),
            scene.container.max + Vec3::Constant(margin)};
}

/// The velocity of the first block that holds @a x (the blocks' own sampling rule).
Vec3 initialVelocity(const Scene& scene, const std::vector<geometry::SolidPtr>& blocks,
                     const Vec3& x) {
    for (std::size_t b = 0; b < blocks.size(); ++b)
        if (inBlock(scene.fluidBlocks[b].shape, *blocks[b], x))
            return scene.fluidBlocks[b].velocity;
    return Vec3::Zero();
}

/// What Simulation::checkStability counts, gathered in one parallel pass.
struct ParticleHealth {
    std::size_t nonFinite = 0;  ///< non-finite position, velocity or density
    std::size_t supersonic = 0; ///< faster than the speed of sound
    std::size_t overDense = 0;  ///< denser than the limit
    float maxSpeed2 = 0.0f;     ///< the largest squared speed

    ParticleHealth& operator+=(const ParticleHealth& o) {
        nonFinite += o.nonFinite;
        supersonic += o.supersonic;
        overDense += o.overDense;
        maxSpeed2 = std::max(maxSpeed2, o.maxSpeed2);
        return *this;
    }
};

ParticleHealth surveyParticles(const FluidParticles& f, std::size_t begin, std::size_t end,
                               float speedOfSound, float densityLimit) {
    const float cs2 = speedOfSound * speedOfSound;
    return tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(begin, end, 4096), ParticleHealth{},
        [&](const tbb::blocked_range<std::size_t>& r, ParticleHealth acc) {
            for (std::size_t i = r.begin(); i != r.end(); ++i) {
                acc.nonFinite +=
                    !f.x[i].allFinite() || !f.v[i].allFinite() || !std::isfinite(f.rho[i]);
                const float v2 = f.v[i].squaredNorm();
                acc.supersonic += v2 > cs2;
                acc.maxSpeed2 = std::max(acc.maxSpeed2, v2);
                acc.overDense += f.rho[i] > densityLimit;
            }
            return acc;
        },
        [](ParticleHealth a, const ParticleHealth& b) { return a += b; });
}

template <typename T>
void permute(std::vector<T>& data, const std::vector<std::uint32_t>& order, std::vector<T>& tmp) {
    tmp.resize(data.size());
    forEachParticle(data.size(), [&](std::size_t i) { tmp[i] = data[order[i]]; });
    data.swap(tmp);
}

} // namespace

float Simulation::latticeMass(float rho0, float d, const Kernels& k) {
    const int reach = static_cast<int>(std::ceil(k.h() / d));
    double sum = 0.0;
    for (int z = -reach; z <= reach; ++z)
        for (int y = -reach; y <= reach; ++y)
            for (int x = -reach; x <= reach; ++x)
                sum += k.density(d * d * static_cast<float>(x * x + y * y + z * z));
    return static_cast<float>(rho0 / sum);
}

Simulation::Simulation(const Scene& scene, const cluster::Processes* processes)
    : mScene(scene), mKernels(scene.supportRadius(), scene.kernelType),
      mMass(latticeMass(scene.fluid.restDensity, scene.particleSpacing, mKernels)),
      mGrid(gridDomain(scene), scene.supportRadius(), slabAxis(scene)),
      mBoundaryGrid(gridDomain(scene), scene.supportRadius(), slabAxis(scene)),
      mForces(makeForces(scene)), mPressure(makePressureSolver(scene, mFluid)), mFlow(scene) {
    if (processes && processes->distributed()) {
        if (const std::string why = mPressure->notDistributable(); !why.empty())
            throw std::invalid_argument(why);
        mSlabs = std::make_unique<Slabs>(*processes, mGrid.layers());
    }
    for (const Shape& o : scene.obstacles) {
        mObstacles.push_back(solidOf(o));
        mMotions.push_back(motionOf(o.motion));
        mBoundaryMoves = mBoundaryMoves || mMotions.back().moves();
    }
    std::vector<geometry::SolidPtr> blocks;
    for (const FluidBlock& b : scene.fluidBlocks)
        blocks.push_back(solidOf(b.shape));
    const std::vector<Vec3> x = sampleFluid(scene);
    if (x.empty() && scene.sources.empty())
        throw std::invalid_argument("the scene's fluid blocks hold no particles");
    mFluid.resize(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
        mFluid.x[i] = x[i];
        mFluid.v[i] = initialVelocity(scene, blocks, x[i]);
        mFluid.id[i] = static_cast<std::uint32_t>(i);
    }
    mNextId = static_cast<std::uint32_t>(x.size());
    // Boundary particles: sorted into their own grid, once when nothing moves, else at every
    // sub-step (placeBoundary). psi = rho0 V_b with the lattice volume V_b = m / rho0 (they
    // sit on the fluid's lattice), see docs/physics.md.
    // Surface-sampled obstacles (Akinci et al. 2012) have psi = rho0 V_b with V_b from the
    // boundary's own number density around each, taken where the scene places the bodies.
    std::vector<int> owner;
    std::vector<Vec3> placed = sampleBoundary(scene, &owner);
    std::vector<float> psi(placed.size(), mMass);
    bool anySurface = false;
    for (const Shape& o : scene.obstacles)
        anySurface = anySurface || o.sampling == Shape::Sampling::Surface;
    if (anySurface) {
        const std::vector<float> volume = boundaryVolumes(placed, mKernels.h());
        const float gamma =
            surfaceBoundaryScale(mKernels.h(), scene.particleSpacing, boundaryLayers(scene));
        for (std::size_t k = 0; k < placed.size(); ++k)
            if (owner[k] >= 0 && scene.obstacles[owner[k]].sampling == Shape::Sampling::Surface)
                psi[k] = gamma * scene.fluid.restDensity * volume[k];
    }
    std::vector<Vec3> normals = boundaryNormals(scene, placed, owner);
    if (mBoundaryMoves) {
        mBoundaryBody = std::move(placed);
        mBoundaryObstacle = std::move(owner);
        mBoundaryPsi = std::move(psi);
        mBoundaryNormal = std::move(normals);
    } else {
        const std::vector<Vec3> still(placed.size(), Vec3::Zero());
        storeBoundary(placed, still, still, psi, normals);
    }
    updateDensities();
}

std::vector<geometry::Pose> Simulation::obstaclePoses() const {
    std::vector<geometry::Pose> poses;
    for (const geometry::RigidMotion& m : mMotions)
        poses.push_back(m.pose(mTime));
    return poses;
}

void Simulation::placeBoundary(double t) {
    if (!mBoundaryMoves)
        return;
    // While settling, the obstacles stand still where they start.
    const bool still = mSettling;
    if (still)
        t = 0.0;
    if (t == mBoundaryTime && still == mBoundaryStill)
        return;
    // From the sampler's order every time, so the boundary's order (and every sum over it)
    // depends on the time alone, not on the history: a restored run places it the same way.
    std::vector<geometry::Pose> poses;
    std::vector<geometry::RigidMotion::Kinematics> rates;
    for (const geometry::RigidMotion& m : mMotions) {
        poses.push_back(m.pose(t));
        rates.push_back(m.kinematics(t));
    }
    const std::size_t n = mBoundaryBody.size();
    std::vector<Vec3>& x = mPlaced.x;
    std::vector<Vec3>& v = mPlaced.v;
    std::vector<Vec3>& a = mPlaced.a;
    x.resize(n);
    v.resize(n);
    a.resize(n);
    forEachParticle(n, [&](std::size_t k) {
        const int o = mBoundaryObstacle[k];
        if (o < 0 || !mMotions[o].moves()) {
            x[k] = mBoundaryBody[k];
            v[k] = a[k] = Vec3::Zero();
            return;
        }
        x[k] = poses[o].apply(mBoundaryBody[k]);
        v[k] = still ? Vec3::Zero() : rates[o].velocity(x[k]);
        a[k] = still ? Vec3::Zero() : rates[o].acceleration(x[k]);
    });
    // The wall normals are the container's alone (boundaryNormals()), which never moves.
    storeBoundary(x, v, a, mBoundaryPsi, mBoundaryNormal);
    mBoundaryTime = t;
    mBoundaryStill = still;
}

void Simulation::storeBoundary(const std::vector<Vec3>& x, const std::vector<Vec3>& v,
                               const std::vector<Vec3>& a, const std::vector<float>& psi,
                               const std::vector<Vec3>& normal) {
    std::vector<std::uint32_t>& order = mPlaced.order;
    mBoundaryGrid.sort(x, order);
    const std::size_t n = x.size();
    mBoundary.x.resize(n);
    mBoundary.v.resize(n);
    mBoundary.a.resize(n);
    mBoundary.psi.resize(n);
    mBoundary.n.resize(n);
    forEachParticle(n, [&](std::size_t i) {
        const std::uint32_t k = order[i];
        mBoundary.x[i] = x[k];
        mBoundary.v[i] = v[k];
        mBoundary.a[i] = a[k];
        mBoundary.psi[i] = psi[k];
        mBoundary.n[i] = normal[k];
    });
}

SimulationState Simulation::state() const {
    if (mSlabs) {
        const FluidParticles all = mSlabs->gather(mFluid);
        return SimulationState{mFrame, mTime, all.x, all.v, all.id, mNextId, all.carried.all()};
    }
    return SimulationState{mFrame, mTime, mFluid.x, mFluid.v, mFluid.id, mNextId,
                           mFluid.carried.all()};
}

void Simulation::restore(const SimulationState& s) {
    const std::size_t n = s.x.size();
    if (s.v.size() != n || s.id.size() != n)
        throw std::invalid_argument("the state's positions, velocities and ids differ in count");
    if (!mScene.particleCountChanges() && n != particleCount())
        throw std::invalid_argument("the state holds " + std::to_string(n) +
                                    " fluid particles, the scene makes " +
                                    std::to_string(particleCount()));
    if (n > s.nextId)
        throw std::invalid_argument("the state holds " + std::to_string(n) +
                                    " fluid particles but its next id is " +
                                    std::to_string(s.nextId));
    std::vector<std::uint32_t> ids = s.id;
    std::sort(ids.begin(), ids.end());
    for (std::size_t i = 0; i < n; ++i) {
        if (ids[i] >= s.nextId || (i > 0 && ids[i] == ids[i - 1]))
            throw std::invalid_argument(
                ids[i] >= s.nextId ? "the state's particle id " + std::to_string(ids[i]) +
                                         " is not below its next id " + std::to_string(s.nextId)
                                   : "the state's particle id " + std::to_string(ids[i]) +
                                         " is repeated");
        if (!s.x[i].allFinite() || !s.v[i].allFinite())
            throw std::invalid_argument("the state holds non-finite positions or velocities");
    }
    if (s.frame < 0 || !(s.time >= 0.0))
        throw std::invalid_argument("the state's frame or time is negative");
    mFluid.carried.restore(s.fields, n); // checks them all before taking any
    mFluid.resize(n);
    mFluid.x = s.x;
    mFluid.v = s.v;
    mFluid.id = s.id;
    mNextId = s.nextId;
    mFrame = s.frame;
    mTime = s.time;
    // The arrays are already in cell order, by cell and id as the sort puts them, so the
    // neighbours, densities and pressures come out as they were at the end of the frame.
    if (mSlabs)
        mSlabs->replicated(); // each process keeps its slab of the whole state
    updateDensities();
}

std::vector<std::string> Simulation::forceNames() const {
    std::vector<std::string> names;
    for (const ForcePtr& f : mForces) names.push_back(f->name());
    return names;
}

void Simulation::findNeighbors() {
    // On several processes: the slabs split anew, particles handed over, the halo fetched.
    if (mSlabs)
        mSlabs->distribute(mFluid, mGrid);
    // Re-sort the fluid by cell every sub-step (counting sort, O(n)) for cache locality, and
    // within a cell by id: the order depends on the particles alone, not on their history or
    // on which process sorts them (on several, distribute() left them in this order already).
    mGrid.sort(mFluid.x, mOrder, &mFluid.id);
    bool moved = false;
    for (std::size_t i = 0; i < mOrder.size() && !moved; ++i) moved = mOrder[i] != i;
    if (moved) {
        std::vector<Vec3> tmp;
        permute(mFluid.x, mOrder, tmp);
        permute(mFluid.v, mOrder, tmp);
        std::vector<std::uint32_t> tmpId;
        permute(mFluid.id, mOrder, tmpId);
        mFluid.carried.permute(mOrder, mScratch);
    }
    // This process's layers and where each starts (after distribute() the owned particles
    // are those layers; alone, all of them).
    const int firstLayer = mSlabs ? mSlabs->firstLayer() : 0;
    const int endLayer = mSlabs ? mSlabs->endLayer() : mGrid.layers();
    std::vector<std::uint32_t> starts(1, mGrid.layerBegin(firstLayer));
    for (int l = firstLayer + 1; l <= endLayer; ++l) starts.push_back(mGrid.layerBegin(l));
    const std::size_t begin = starts.front(), end = starts.back();
    if (mSlabs && (begin != mSlabs->ownBegin() || end != mSlabs->ownEnd()))
        throw std::logic_error("Simulation: the owned particles are not this process's layers");
    mPartition.update(begin, end, std::move(starts), firstLayer, mGrid.layers(), mSlabs.get());
    const float h = mKernels.h();
    // The halo's own lists only when the pressure solver's passes run over it; the other
    // passes compute the owned particles alone and refresh the halo (Partition.h).
    const bool all = !mSlabs || mPressure->needsHaloNeighbours();
    const std::size_t first = all ? 0 : begin, last = all ? mFluid.size() : end;
    mGrid.buildLists(mFluid.x, mFluid.x, h, mFluidNeighbors, first, last);
    mBoundaryGrid.buildLists(mFluid.x, mBoundary.x, h, mBoundaryNeighbors, first, last);
}

StepContext Simulation::context() {
    return StepContext{mFluid,   mBoundary, mFluidNeighbors,          mBoundaryNeighbors,
                       mKernels, mMass,     mScene.fluid.restDensity, mTime,
                       mBoundaryMoves, &mPartition};
}

void Simulation::updateDensities() {
    placeBoundary(mTime);
    findNeighbors();
    StepContext ctx = context();
    mPressure->findDensities(ctx);
    const FluidParticles& f = mFluid;
    mStepMaxDensityError = tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(ownBegin(), ownEnd(), 4096), -1.0f,
        [&](const tbb::blocked_range<std::size_t>& r, float acc) {
            for (std::size_t i = r.begin(); i != r.end(); ++i) acc = std::max(acc, f.rho[i]);
            return acc;
        },
        [](float a, float b) { return std::max(a, b); });
    mStepMaxDensityError = largest(mStepMaxDensityError) / mScene.fluid.restDensity - 1.0f;
}

void Simulation::computeAccelerations(StepContext& ctx) {
    FluidParticles& f = mFluid;
    std::fill(f.a.begin(), f.a.end(), Vec3::Zero());
    for (const ForcePtr& force : mForces) force->prepare(ctx);
    for (const ForcePtr& force : mForces) force->addAccelerations(ctx);
    mPressure->addAccelerations(ctx);
    mMaxAcceleration = tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(ownBegin(), ownEnd(), 4096), 0.0f,
        [&](const tbb::blocked_range<std::size_t>& r, float acc) {
            for (std::size_t i = r.begin(); i != r.end(); ++i)
                acc = std::max(acc, f.a[i].squaredNorm());
            return acc;
        },
        [](float a, float b) { return std::max(a, b); });
    mMaxAcceleration = std::sqrt(largest(mMaxAcceleration));
}

std::vector<geometry::SolidPtr> Simulation::obstaclesAt(double t) const {
    std::vector<geometry::SolidPtr> obstacles;
    for (std::size_t o = 0; o < mObstacles.size(); ++o)
        obstacles.push_back(mMotions[o].moves()
                                ? std::make_shared<geometry::PosedSolid>(mObstacles[o],
                                                                         mMotions[o].pose(t))
                                : mObstacles[o]);
    return obstacles;
}

bool Simulation::exchangeParticles(double before, double after) {
    if (!mFlow.active() || mSettling)
        return false;
    if (mSlabs) {
        // Each process removes from its own particles and the first one adds the emitted
        // ones, which the next distribute() hands to their slabs' owners. The halo goes first
        // (it is fetched again then), so the neighbour search must follow: true.
        mSlabs->dropHalo(mFluid);
        const cluster::Processes& p = mSlabs->processes();
        const std::size_t removed = p.sum(std::uint64_t(mFlow.remove(mFluid, after)));
        const std::size_t emitted =
            mFlow.emits(before, after)
                ? mFlow.emit(mFluid, before, after, obstaclesAt(after), mNextId,
                             [&p](std::vector<std::uint64_t>& blocked) { blocked = p.sum(blocked); },
                             p.first())
                : 0;
        mSlabs->ownAll(mFluid);
        mRemoved += removed;
        mEmitted += emitted;
        return true;
    }
    const std::size_t removed = mFlow.remove(mFluid, after);
    // The obstacles are posed only when a layer is due (every d / speed seconds).
    const std::size_t emitted = mFlow.emits(before, after)
                                    ? mFlow.emit(mFluid, before, after, obstaclesAt(after), mNextId)
                                    : 0;
    mRemoved += removed;
    mEmitted += emitted;
    return removed + emitted > 0;
}

void Simulation::resolveCollisions(double t) {
    // Step 4 of the seed's loop: a particle that got past the boundary particles is put back
    // on the solid's surface and loses its velocity into the solid (relative to a moving
    // one). With boundary particles this is a safety net that rarely acts; it makes leaks
    // impossible.
    FluidParticles& f = mFluid;
    const Box& c = mScene.container;
    // The obstacles where they are at t, and their bounds, once per sub-step.
    if (mSettling) // the obstacles stand still where they start
        t = 0.0;
    const std::vector<geometry::SolidPtr> obstacles = obstaclesAt(t);
    std::vector<Box> bounds;
    for (const geometry::SolidPtr& o : obstacles)
        bounds.push_back(o->bounds());
    // Beyond the outermost layer of wall particles: the fluid went through the wall. Across an
    // open face the fluid leaves (exchangeParticles removes it).
    const float wall = boundaryLayers(mScene) * mScene.particleSpacing;
    std::array<bool, 6> open = mScene.openFaces;
    std::atomic<std::size_t> escaped{0};
    const std::size_t first = ownBegin();
    forEachParticle(ownEnd() - first, [&](std::size_t k) {
        const std::size_t i = first + k;
        Vec3& x = f.x[i];
        Vec3& v = f.v[i];
        bool through = false;
        for (int a = 0; a < 3; ++a) {
            if (x[a] < c.min[a] && !open[2 * a]) {
                through = through || x[a] < c.min[a] - wall;
                x[a] = c.min[a];
                v[a] = std::max(v[a], 0.0f);
            }
            if (x[a] > c.max[a] && !open[2 * a + 1]) {
                through = through || x[a] > c.max[a] + wall;
                x[a] = c.max[a];
                v[a] = std::min(v[a], 0.0f);
            }
        }
        if (through)
            escaped.fetch_add(1, std::memory_order_relaxed);
        for (std::size_t o = 0; o < obstacles.size(); ++o) {
            if (!bounds[o].contains(x) || !obstacles[o]->inside(x))
                continue;
            const geometry::SurfacePoint surface = obstacles[o]->closest(x);
            x = surface.point;
            const Vec3 vWall =
                mMotions[o].moves() && !mSettling ? mMotions[o].velocityAt(x, t) : Vec3::Zero();
            const float vn = (v - vWall).dot(surface.normal);
            if (vn < 0.0f)
                v -= vn * surface.normal;
        }
    });
    mEscaped += escaped.load();
}

double Simulation::step(double remaining) {
    // The skeleton of every pressure solver (pressure/PressureSolver.h).
    StepContext ctx = context();
    mPressure->beginStep(ctx);
    computeAccelerations(ctx);
    const double dt =
        clipToFrame(mPressure->timeStep(ctx, mMaxAcceleration, mScene.time.maxTimeStep), remaining);
    // Symplectic Euler, eqs. (13) to (15), of the owned particles (the halo's are replaced).
    FluidParticles& f = mFluid;
    const float h = static_cast<float>(dt);
    const std::size_t first = ownBegin(), owned = ownEnd() - first;
    forEachParticle(owned, [&](std::size_t k) { f.v[first + k] += f.a[first + k] * h; });
    refreshHalo(ctx, f.v); // advance() may read the neighbours' new velocities
    mPressure->advance(ctx, dt); // with the new velocities at the old positions
    forEachParticle(owned, [&](std::size_t k) { f.x[first + k] += f.v[first + k] * h; });
    mPressure->endMove(ctx);
    if (mSettling) {
        const float keep = static_cast<float>(std::exp(-dt / mScene.time.settleDamping));
        forEachParticle(owned, [&](std::size_t k) { f.v[first + k] *= keep; });
    }
    resolveCollisions(mTime + dt);
    const double before = mTime;
    mTime += dt;
    // Not past the frame's end, which the last sub-step may overshoot by rounding: the next
    // frame (and a run restored from this one) emits from the frame time on.
    exchangeParticles(before, std::min(mTime, mFrameEnd));
    updateDensities(); // neighbours, density and pressure of the new positions
    return dt;
}

void Simulation::checkStability(const char* where) {
    // Each check names the frame, the time, how many particles fail it and a remedy.
    const std::string at = "frame " + std::to_string(mFrame + 1) + ", t = " +
                           std::to_string(mTime) + " s: ";
    const std::string hint =
        mScene.pressure.solver == PressureSolverKind::Dfsph
            ? "; try a smaller time.maxTimeStep, a larger pressure.maxIterations (deep water at "
              "a fine spacing, docs/physics.md \"DFSPH\") or a smaller pressure.cflNumber"
            : "; try a smaller time.timeStepScale or a higher fluid.speedOfSound";
    ParticleHealth health = surveyParticles(mFluid, ownBegin(), ownEnd(),
                                            mScene.fluid.speedOfSound,
                                            2.0f * mScene.fluid.restDensity);
    std::size_t escapedTotal = mEscaped;
    if (mSlabs) { // every process sees the whole fluid's counts and throws alike
        const cluster::Processes& p = mSlabs->processes();
        const std::vector<std::uint64_t> counts =
            p.sum(std::vector<std::uint64_t>{health.nonFinite, health.supersonic,
                                             health.overDense, mEscaped});
        health.nonFinite = counts[0];
        health.supersonic = counts[1];
        health.overDense = counts[2];
        escapedTotal = counts[3];
        health.maxSpeed2 = p.max(health.maxSpeed2);
    }
    const std::size_t count = particleCount();
    const std::size_t bad = health.nonFinite;
    std::ostringstream msg;
    if (bad > 0) {
        msg << at << bad << " of " << count
            << " particles have non-finite position, velocity or density (" << where << ")"
            << hint;
        throw SimulationError(msg.str());
    }
    if (escapedTotal > 0) {
        msg << at << escapedTotal << " times a particle passed through every layer of the "
            << "container's wall particles within one sub-step (" << where
            << "; put back inside, but the pressure no longer holds the fluid)" << hint;
        throw SimulationError(msg.str());
    }
    const float cs = mScene.fluid.speedOfSound;
    const std::size_t fast = health.supersonic;
    const float vmax2 = health.maxSpeed2;
    if (fast > 0) {
        msg << at << fast << " of " << count << " particles move faster than the speed of sound "
            << cs << " m/s (the fastest " << std::sqrt(vmax2) << " m/s, " << where
            << (mScene.pressure.solver == PressureSolverKind::Dfsph
                    ? "); the solves no longer hold the fluid together"
                    : "); the weakly compressible model no longer holds")
            << hint;
        throw SimulationError(msg.str());
    }
    if (mStepMaxDensityError > 1.0f) {
        const std::size_t dense = health.overDense;
        msg << at << "density error " << mStepMaxDensityError * 100.0f << "% exceeds 100% at "
            << dense << " of " << count << " particles (" << where << ")" << hint;
        throw SimulationError(msg.str());
    }
}

Simulation::SettleStats Simulation::settle() {
    SettleStats s;
    const double length = mScene.time.settle;
    if (!(length > 0.0))
        return s;
    if (mFrame != 0 || mTime != 0.0)
        throw std::logic_error("Simulation::settle() after the run has started");
    mSettling = true;
    try {
        updateDensities(); // the obstacles placed still
        while (length - mTime > 1e-9 * length) {
            step(length - mTime);
            if (++s.substeps % 16 == 0)
                checkStability("while settling");
        }
        checkStability("at the end of the settling");
    } catch (...) {
        mSettling = false;
        throw;
    }
    mSettling = false;
    const FluidParticles& f = mFluid;
    float vmax2 = 0.0f;
    for (std::size_t i = ownBegin(); i < ownEnd(); ++i)
        vmax2 = std::max(vmax2, f.v[i].squaredNorm());
    s.maxSpeed = std::sqrt(largest(vmax2));
    std::fill(mFluid.v.begin(), mFluid.v.end(), Vec3::Zero());
    mTime = 0.0;
    updateDensities(); // the obstacles where their motion starts
    return s;
}

FrameStats Simulation::advanceFrame() {
    const auto start = std::chrono::steady_clock::now();
    FrameStats s;
    const double target = (mFrame + 1) / mScene.time.fps;
    s.minTimeStep = 1e30;
    mEmitted = mRemoved = 0;
    mFrameEnd = target;
    const SolverCounters counted = mPressure->counters();
    while (target - mTime > 1e-9 * target) {
        const double dt = step(target - mTime);
        ++s.substeps;
        s.minTimeStep = std::min(s.minTimeStep, dt);
        s.maxTimeStep = std::max(s.maxTimeStep, dt);
        s.maxDensityError = std::max(s.maxDensityError, mStepMaxDensityError);
        if (s.substeps % 16 == 0) checkStability("during the frame");
    }
    const double reached = mTime;
    mTime = target;
    // The last sub-step ends at the frame time up to rounding; a moving boundary is placed at
    // the frame time itself, and a layer a source emits in between is added, as a run
    // restored from this frame's state has them.
    const bool exchanged = exchangeParticles(std::min(reached, target), target);
    mFrameEnd = std::numeric_limits<double>::infinity();
    if (mBoundaryMoves || exchanged)
        updateDensities();
    checkStability("at the end of the frame");
    ++mFrame;

    // The frame's statistics from the whole fluid in its one order, whatever the processes.
    if (mSlabs)
        mOutput = mSlabs->gather(mFluid); // on the first process
    const FluidParticles& all = output();
    const float rho0 = mScene.fluid.restDensity;
    double ke = 0.0, err = 0.0;
    float vmax2 = 0.0f;
    for (std::size_t i = 0; i < all.size(); ++i) {
        const float v2 = all.v[i].squaredNorm();
        ke += 0.5 * mMass * v2;
        vmax2 = std::max(vmax2, v2);
        err += std::max(0.0f, all.rho[i] - rho0) / rho0;
    }
    s.frame = mFrame;
    s.time = mTime;
    s.kineticEnergy = ke;
    s.maxSpeed = std::sqrt(vmax2);
    s.meanDensityError = all.size() ? static_cast<float>(err / all.size()) : 0.0f;
    s.emitted = mEmitted;
    s.removed = mRemoved;
    const SolverCounters now = mPressure->counters();
    s.pressureSolves = now.pressureSolves - counted.pressureSolves;
    s.pressureIterations = now.pressureIterations - counted.pressureIterations;
    s.divergenceIterations = now.divergenceIterations - counted.divergenceIterations;
    s.unconvergedSolves = now.unconverged - counted.unconverged;
    if (s.substeps == 0) s.minTimeStep = 0.0;
    s.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return s;
}

Simulation::OutputShare Simulation::outputShare(double below, double above) const {
    OutputShare share;
    if (!mSlabs) return share;
    // The slabs' boundaries along the axis: the split's layer starts, the outer ones open.
    // (split() starts at layer 0 and ends at the layer count).
    const std::vector<int>& first = mSlabs->split();
    auto boundary = [&](int layer) {
        if (layer <= 0) return -std::numeric_limits<double>::infinity();
        if (layer >= mGrid.layers()) return std::numeric_limits<double>::infinity();
        return mGrid.layerStart(layer);
    };
    const std::size_t processes = first.size() - 1;
    std::vector<double> from(processes), to(processes);
    for (std::size_t r = 0; r < processes; ++r) {
        from[r] = boundary(first[r]) - below;
        to[r] = boundary(first[r + 1]) + above;
    }
    share.axis = mGrid.slabAxis();
    share.from = boundary(mSlabs->firstLayer());
    share.to = boundary(mSlabs->endLayer());
    share.particles = mSlabs->window(mFluid, share.axis, from, to);
    return share;
}

} // namespace sph
