#include "SimRun.h"

#include "FramePipeline.h"
#include "ObstacleOutput.h"
#include "Progress.h"
#include "RunFolder.h"
#include "RunStart.h"
#include "StatsLog.h"

#include "solver/Checkpoint.h"
#include "solver/SceneReader.h"

#include <sph/Version.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>

namespace fs = std::filesystem;

namespace sph::tools {
namespace {

/// Set by the first SIGINT or SIGTERM: the run stops after the frame it is computing, with
/// its restart state written. A second signal stops at once (the default action).
volatile std::sig_atomic_t gStopRequested = 0;

extern "C" void requestStop(int sig) {
    gStopRequested = 1;
    std::signal(sig, SIG_DFL);
}

/// From install() until it is destroyed, SIGINT and SIGTERM ask the run to stop
/// (requestStop); then the handlers from before come back, so that a second run in the same
/// process starts with no stop requested and a caller's own handlers are its again.
class StopOnSignal {
public:
    StopOnSignal() = default;
    StopOnSignal(const StopOnSignal&) = delete;
    StopOnSignal& operator=(const StopOnSignal&) = delete;
    void install() {
        gStopRequested = 0;
        mInt = std::signal(SIGINT, requestStop);
        mTerm = std::signal(SIGTERM, requestStop);
        mInstalled = true;
    }
    ~StopOnSignal() {
        if (!mInstalled) return;
        if (mInt != SIG_ERR) std::signal(SIGINT, mInt);
        if (mTerm != SIG_ERR) std::signal(SIGTERM, mTerm);
    }

private:
    bool mInstalled = false;
    void (*mInt)(int) = SIG_DFL;
    void (*mTerm)(int) = SIG_DFL;
};

} // namespace

/// What run() holds while it runs (the folder's on the first process alone), destroyed in
/// reverse: the pipeline's threads are waited for first, the folder's lock is let go last.
struct SimRun::Output {
    std::string sceneJson;
    // The first process's view of the folder: the lock, what is there.
    std::unique_ptr<RunLock> lock;
    std::unique_ptr<RunFolder> folder;
    int firstFrame = 1;
    std::unique_ptr<StatsLog> stats;
    volume::RasterSettings raster;
    // On several processes: how far beyond its slab a process needs the particles.
    volume::ShareReach reach;
    // The obstacles' mesh beside the frames (written again by a run from frame 1).
    std::unique_ptr<ObstacleOutput> obstacles;
    std::unique_ptr<ProgressBar> bar;
    long totalSteps = 0;
    double simSeconds = 0.0;
    std::unique_ptr<FramePipeline> frames;
};

SimRun::SimRun(SimOptions options, cluster::Processes& processes)
    : mOptions(std::move(options)), mProcesses(processes), mLead(processes.first()),
      mStem(fs::path(mOptions.scenePath).stem().string()) {
    mOptions.quiet = mOptions.quiet || !mLead;
    int threads = mOptions.threads;
    if (threads == 0)
        threads = mProcesses.defaultThreads();
    if (threads > 0)
        mThreadLimit = std::make_unique<tbb::global_control>(
            tbb::global_control::max_allowed_parallelism, threads);
}

void SimRun::readScene() {
    std::vector<std::string> sets = mOptions.sets;
    if (mOptions.frames > 0)
        sets.push_back("time.frames=" + std::to_string(mOptions.frames));
    mScene = sph::readScene(mOptions.scenePath, sets);
    for (const std::string& w : mScene.warnings)
        if (mLead)
            std::fprintf(stderr, "sph_sim: warning: %s\n", w.c_str());
}

void SimRun::setUp() {
    mSimulation.emplace(mScene, &mProcesses);
}

SimRun::Outcome SimRun::run() {
    if (!mSimulation)
        throw std::logic_error("SimRun::run() before setUp()");
    const auto start = std::chrono::steady_clock::now();
    StopOnSignal signals; // outlives out: a signal while its threads are waited for still asks
    Output out;
    out.sceneJson = checkpointSceneJson(mScene);
    if (!openFolder(out))
        return Outcome::NothingToDo;
    if (out.firstFrame == 1)
        settle();
    prepareOutput(out);
    signals.install();
    for (int f = out.firstFrame; f <= mScene.time.frames; ++f)
        if (const int stopped = computeFrame(out, f))
            return interrupted(out, stopped);
    out.frames->finishShares();
    const std::string waited = waitedText();
    if (!mLead)
        return Outcome::Complete;
    out.frames->waitForWriter();
    out.bar->finish();
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    report(out, wall, waited);
    return Outcome::Complete;
}

/// time.settle before frame 1 of a run that starts afresh (a resumed one has settled).
void SimRun::settle() {
    const double length = mScene.time.settle;
    if (!(length > 0.0))
        return;
    const bool say = mLead && !mOptions.quiet;
    if (say)
        std::fprintf(stderr, "sph_sim: settling %g s before frame 1 (damping time %g s)\n", length,
                     mScene.time.settleDamping);
    const auto start = std::chrono::steady_clock::now();
    const Simulation::SettleStats s = mSimulation->settle();
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (say)
        std::fprintf(stderr,
                     "sph_sim: settled in %d sub-steps, %.1f s (the fastest particle %.3g m/s "
                     "when let go, then at rest)\n",
                     s.substeps, wall, s.maxSpeed);
}

/// The first process opens the folder and decides where the run starts (RunStart.h); every
/// process learns it and restores the state to resume from. False: nothing to do.
bool SimRun::openFolder(Output& out) {
    RunStart start;
    if (mLead) {
        fs::create_directories(mOptions.outDir);
        out.lock = std::make_unique<RunLock>(mOptions.outDir, mStem);
        out.folder = std::make_unique<RunFolder>(mOptions.outDir, mStem);
        start = startInFolder(*out.folder, mOptions, mStem, mScene, out.sceneJson);
    }
    const int status = mProcesses.max(start.status);
    if (status > 0)
        throw RunRefused(start.refusal);
    if (status == 0)
        return false;
    const std::string resumeState = mProcesses.broadcast(start.resumeState);
    if (!resumeState.empty())
        restore(out, resumeState);
    return true;
}

void SimRun::restore(Output& out, const std::string& resumeState) {
    Simulation& sim = *mSimulation;
    // Every process reads the state and keeps its slab of it.
    try {
        sim.restore(readCheckpoint(resumeState).state);
    } catch (const std::invalid_argument& e) {
        throw RunRefused("cannot resume from " + resumeState + ": " + e.what());
    }
    out.firstFrame = sim.frame() + 1;
    if (!mLead)
        return;
    const std::vector<int> missing = out.folder->missingFrames(sim.frame());
    if (!missing.empty())
        std::fprintf(stderr,
                     "sph_sim: warning: %zu frames before the restart state "
                     "are missing from %s (the first: %d); they are not written "
                     "again\n",
                     missing.size(), mOptions.outDir.c_str(), missing.front());
    out.folder->removeAfter(sim.frame());
    if (!mOptions.quiet)
        std::fprintf(stderr, "sph_sim: resuming %s at frame %d (t = %g s)\n", mStem.c_str(),
                     out.firstFrame, sim.time());
}

volume::RasterSettings frameRasterSettings(const Scene& scene, const Simulation& sim, float prune) {
    volume::RasterSettings raster;
    raster.voxelSize = scene.voxelSize();
    raster.supportRadius = sim.supportRadius();
    raster.particleMass = sim.particleMass();
    raster.restDensity = scene.fluid.restDensity;
    raster.particleSpacing = scene.particleSpacing;
    raster.pruneBelow = prune;
    // The density grid with the solver's own density kernel (kernel.type).
    raster.densityKernel =
        scene.kernelType == KernelType::CubicSpline  ? volume::DensityKernel::CubicSpline
        : scene.kernelType == KernelType::WendlandC2 ? volume::DensityKernel::WendlandC2
                                                     : volume::DensityKernel::Poly6;
    raster.kernel = scene.output.surfaceKernel == SurfaceKernel::Anisotropic
                        ? volume::SurfaceKernel::Anisotropic
                        : volume::SurfaceKernel::Isotropic;
    // The scene table's defaults (solver/, which cannot see volume/) are the library's.
    static_assert(
        OutputSettings{}.anisotropyRadius == volume::AnisotropySettings{}.radiusFactor &&
            OutputSettings{}.anisotropySmoothing == volume::AnisotropySettings{}.smoothing &&
            OutputSettings{}.anisotropyInflation == volume::AnisotropySettings{}.inflation &&
            OutputSettings{}.anisotropyMaxStretch == volume::AnisotropySettings{}.maxStretch,
        "output.anisotropy* defaults differ from volume::AnisotropySettings");
    raster.anisotropy.radiusFactor = scene.output.anisotropyRadius;
    raster.anisotropy.smoothing = scene.output.anisotropySmoothing;
    raster.anisotropy.inflation = scene.output.anisotropyInflation;
    raster.anisotropy.maxStretch = scene.output.anisotropyMaxStretch;
    return raster;
}

volume::RasterSettings SimRun::rasterSettings() const {
    return frameRasterSettings(mScene, *mSimulation, mOptions.prune);
}

/// What runs: particles, frames, processes, forces, pressure solver, kernels.
void SimRun::announce() const {
    const Simulation& sim = *mSimulation;
    std::string models;
    for (const std::string& name : sim.forceNames())
        models += " " + name;
    std::string pressure = sim.pressureSolverName();
    char visc[64];
    std::snprintf(visc, sizeof visc, " (artificial viscosity %g)",
                  mScene.fluid.artificialViscosity);
    pressure += visc;
    std::fprintf(stderr,
                 "sph_sim: %s: %zu fluid and %zu boundary particles, %d frames at %g fps -> %s%s\n"
                 "sph_sim: forces:%s, %s, kernels %s\n",
                 mOptions.scenePath.c_str(), sim.particleCount(), sim.boundary().size(),
                 mScene.time.frames, mScene.time.fps, mOptions.outDir.c_str(),
                 mProcesses.distributed()
                     ? (", " + std::to_string(mProcesses.size()) + " processes").c_str()
                     : "",
                 models.c_str(), pressure.c_str(), kernelName(mScene.kernelType));
}

/// The statistics, the raster settings, the obstacles' mesh, the progress bar and the
/// pipeline the frames leave by.
void SimRun::prepareOutput(Output& out) {
    if (mLead)
        out.stats = std::make_unique<StatsLog>(out.folder->statsPath(), out.firstFrame - 1);
    out.raster = rasterSettings();
    out.reach = volume::shareReach(out.raster);
    volume::WriteOptions write;
    write.half = mOptions.half;
    write.surface = !mOptions.noSurface;
    write.velocity = !mOptions.noVel;
    // The anisotropic `surface` moved out by the flat-surface shift, so it keeps the volume.
    write.surfaceOffset = volume::flatSurfaceShift(out.raster, volume::FrameMetadata{}.isoValue);
    if (!mOptions.quiet)
        announce();
    if (mLead) {
        out.obstacles = std::make_unique<ObstacleOutput>(mScene, out.raster.voxelSize);
        out.obstacles->writeStill(*out.folder, out.firstFrame == 1);
        if (!mOptions.noPoints)
            out.folder->createPointsFolder();
        out.bar =
            std::make_unique<ProgressBar>(mScene.time.frames, !mOptions.quiet, out.firstFrame - 1);
    }
    FrameFiles files;
    files.folder = out.folder.get();
    files.stats = out.stats.get();
    files.obstacles = out.obstacles.get();
    files.sceneJson = out.sceneJson;
    files.points = !mOptions.noPoints;
    files.collision = !mOptions.noCollision;
    out.frames = std::make_unique<FramePipeline>(mProcesses, out.raster, write, std::move(files));
}

/// Computes frame @a f and hands it to the pipeline; the frame's number when the run stops
/// after it (a signal), else 0.
int SimRun::computeFrame(Output& out, int f) {
    Simulation& sim = *mSimulation;
    const FrameStats s = sim.advanceFrame();
    out.totalSteps += s.substeps;
    out.simSeconds += s.wallSeconds;
    // Every process stops at the same frame (a signal may reach them apart).
    const bool stopping =
        mProcesses.max(int(gStopRequested != 0)) != 0 && s.frame < mScene.time.frames;
    const int every = mOptions.checkpointEvery;
    const bool writeState =
        every > 0 && (s.frame % every == 0 || s.frame == mScene.time.frames || stopping);
    SimulationState state;
    if (writeState)
        state = sim.state(); // gathered on the first process
    const std::shared_ptr<FrameJob> job = frameJob(s, writeState, std::move(state));
    if (mLead)
        out.bar->update(f, s.substeps, s.substeps * double(sim.particleCount()) / s.wallSeconds);
    if (!mProcesses.distributed()) {
        out.frames->submit(job);
    } else {
        // Each process rasterises the leaves of its slab from its particles and the
        // halo they need, in a thread of its own while the next frame is computed;
        // the shares meet on the first process a frame later (finishShares), which
        // then writes the frame.
        out.frames->share(job, sim.outputShare(out.reach.below, out.reach.above));
    }
    return stopping ? s.frame : 0;
}

/// The frame to write for @a s (empty but on the first process).
std::shared_ptr<FrameJob> SimRun::frameJob(const FrameStats& s, bool writeState,
                                           SimulationState state) const {
    auto job = std::make_shared<FrameJob>();
    if (!mLead)
        return job;
    // On several processes, the whole fluid is gathered on the first.
    const FluidParticles& all = mSimulation->output();
    job->x = all.x;
    job->v = all.v;
    job->rho = all.rho;
    job->id = all.id;
    job->stats = s;
    job->meta.frame = s.frame;
    job->meta.time = s.time;
    job->meta.fps = mScene.time.fps;
    job->meta.sceneName = mScene.name;
    job->writeState = writeState;
    job->state = std::move(state);
    return job;
}

/// Stops after @a frame, once it is written, and says how to continue.
SimRun::Outcome SimRun::interrupted(Output& out, int frame) {
    out.frames->finishShares();
    if (!mLead)
        return Outcome::Interrupted;
    out.frames->waitForWriter();
    out.bar->finish();
    if (mOptions.checkpointEvery > 0)
        std::fprintf(stderr,
                     "sph_sim: interrupted after frame %d of %d; its frame and "
                     "restart state are complete; continue with: sph_sim %s -o %s "
                     "--resume\n",
                     frame, mScene.time.frames, mOptions.scenePath.c_str(),
                     mOptions.outDir.c_str());
    else
        std::fprintf(stderr,
                     "sph_sim: interrupted after frame %d of %d (no restart "
                     "states with --checkpoint-every 0)\n",
                     frame, mScene.time.frames);
    return Outcome::Interrupted;
}

/// How long each process waited for the others (and moved data): the imbalance. Collective;
/// empty on one process.
std::string SimRun::waitedText() const {
    std::string waited;
    if (mProcesses.distributed()) {
        std::vector<double> each(static_cast<std::size_t>(mProcesses.size()), 0.0);
        each[static_cast<std::size_t>(mProcesses.rank())] = mProcesses.waitedSeconds();
        each = mProcesses.sum(each);
        waited = "; processes waiting for each other";
        for (std::size_t r = 0; r < each.size(); ++r) {
            char text[32];
            std::snprintf(text, sizeof text, "%s %.1f s", r ? "," : "", each[r]);
            waited += text;
        }
    }
    return waited;
}

/// The run's summary line (stdout), after @a wall seconds.
void SimRun::report(const Output& out, double wall, const std::string& waited) const {
    const Simulation& sim = *mSimulation;
    const double simulated = sim.time() - (out.firstFrame - 1) / mScene.time.fps;
    // An iterative pressure solver says how hard it worked.
    const SolverCounters solver = sim.pressureCounters();
    char iterations[128] = "";
    if (solver.pressureSolves > 0)
        std::snprintf(iterations, sizeof iterations,
                      " (%.1f pressure and %.1f divergence iterations each)",
                      solver.meanPressureIterations(), solver.meanDivergenceIterations());
    std::printf("sph_sim: %d frames (%.3f s simulated) in %s: %ld sub-steps%s, %.2fM fluid "
                "particle-steps/s, %.1f wall s per simulated s%s; frames in %s\n",
                mScene.time.frames - out.firstFrame + 1, simulated,
                ProgressBar::formatSeconds(wall).c_str(), out.totalSteps, iterations,
                out.totalSteps * double(sim.particleCount()) / out.simSeconds * 1e-6,
                wall / simulated, waited.c_str(), mOptions.outDir.c_str());
}

} // namespace sph::tools
