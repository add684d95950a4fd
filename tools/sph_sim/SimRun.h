#pragma once
/// @file SimRun.h
/// One run of sph_sim: a JSON scene simulated frame by frame into its run folder (RunFolder.h),
/// one sparse VDB file a frame, resumed from and checkpointed to restart states, stopped by
/// SIGINT or SIGTERM after the frame it is computing. Under mpirun every process runs its slab
/// of the fluid (docs/parallel.md); the first one alone reads and writes the run's folder and
/// speaks. It throws and never exits: tools/sph_sim/main.cc turns what it throws into
/// messages and exit statuses.

#include "solver/Scene.h"
#include "solver/Simulation.h"
#include "volume/ParticleView.h"

#include <cluster/Processes.h>

#include <tbb/global_control.h>

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace sph::tools {

struct FrameJob; // FramePipeline.h

/// What the command line chooses (see main.cc for each option's meaning).
struct SimOptions {
    std::string scenePath;
    std::string outDir = "frames";
    int frames = 0;                ///< overrides time.frames when > 0
    int threads = 0;               ///< 0: cluster::Processes::defaultThreads()
    std::vector<std::string> sets; ///< scene overrides, "key.path=value"
    bool resume = false, overwrite = false, force = false;
    int checkpointEvery = 1; ///< 0: never
    bool quiet = false;
    bool half = false, noSurface = false, noPoints = false, noVel = false, noCollision = false;
    float prune = 1e-3f;
};

/// How the frames of @a sim (a run of @a scene) are rasterised: its support, mass and density
/// kernel (kernel.type), output.voxelSize, output.surfaceKernel and its anisotropy, voxels at
/// or below @a prune inactive (--prune). The `density` grid sph_sim writes is
/// volume::rasterize() of the particles with these.
volume::RasterSettings frameRasterSettings(const Scene& scene, const Simulation& sim,
                                           float prune = SimOptions{}.prune);

/// The run refuses to start or to go on: the folder holds another run, or a restart state of
/// a changed scene or one that cannot be restored. what() is the reason as the first process
/// says it after "sph_sim: SCENE: " (only the first looks at the folder: the others' is
/// empty). Thrown by every process alike.
class RunRefused : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

class SimRun {
public:
    enum class Outcome {
        Complete,    ///< every frame is written
        NothingToDo, ///< --resume of a run whose last frame is written
        Interrupted, ///< stopped by a signal after a frame that is written
    };

    /// Limits TBB to @a options.threads worker threads (else @a processes' default) while it
    /// lives; @a processes must outlive it.
    SimRun(SimOptions options, cluster::Processes& processes);
    SimRun(const SimRun&) = delete;
    SimRun& operator=(const SimRun&) = delete;

    /// Reads the scene with the overrides (and --frames); the first process says its warnings.
    /// @throw SceneError, or another std::exception for a file that cannot be read.
    void readScene();
    /// Samples the scene's particles (allocates; nothing is written before this).
    /// @throw std::invalid_argument for a scene the solver cannot run (every process alike);
    ///        another std::exception for this process's own failure (memory).
    void setUp();
    /// Runs the frames from frame 1 or from the restart state (after setUp()).
    /// @throw RunRefused; SimulationError when the simulation becomes unstable (every process
    ///        alike); another std::exception for this process's own failure (a write, the
    ///        folder's lock, memory), which leaves the other processes waiting for it.
    Outcome run();

private:
    struct Output;
    bool openFolder(Output& out);
    void settle();
    void restore(Output& out, const std::string& resumeState);
    volume::RasterSettings rasterSettings() const;
    void announce() const;
    void prepareOutput(Output& out);
    int computeFrame(Output& out, int f);
    std::shared_ptr<FrameJob> frameJob(const FrameStats& s, bool writeState,
                                       SimulationState state) const;
    Outcome interrupted(Output& out, int frame);
    std::string waitedText() const;
    void report(const Output& out, double wall, const std::string& waited) const;

    SimOptions mOptions; // quiet also on every process but the first
    cluster::Processes& mProcesses;
    const bool mLead; // the first process
    std::unique_ptr<tbb::global_control> mThreadLimit;
    std::string mStem;
    Scene mScene;
    std::optional<Simulation> mSimulation;
};

} // namespace sph::tools
