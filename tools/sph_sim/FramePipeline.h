#pragma once
/// @file FramePipeline.h
/// The frames' way from the solver to the run folder. Frames are written in a thread of their
/// own while the solver computes the next frame, at most one frame behind. Per frame the order
/// stays obstacle mesh, frame, statistics, then restart state, and frame after frame: a kill
/// between them leaves a state that is older than the newest frame, and resuming rewrites that
/// frame (and its obstacle mesh) identically. A write that fails stops the run at the next
/// frame. On several processes each rasterises its share of a frame in a thread of its own
/// too, and the shares meet on the first process a frame later.

#include "ObstacleOutput.h"
#include "RunFolder.h"
#include "StatsLog.h"

#include "solver/Simulation.h"
#include "volume/FrameWriter.h"

#include <cluster/Processes.h>

#include <future>
#include <memory>
#include <string>
#include <vector>

namespace sph::tools {

/// What is written for one frame, taken from the simulation when the frame is complete, so
/// that it can be written while the solver computes the next one.
struct FrameJob {
    /// On several processes: the first process's share of the frame's grids, and the other
    /// processes' shares (packed), which the writer merges into it.
    std::shared_ptr<volume::SharedRaster> rasterised;
    std::vector<std::string> otherShares;
    FrameStats stats;
    std::vector<Vec3> x, v;
    std::vector<float> rho;
    std::vector<std::uint32_t> id;
    volume::FrameMetadata meta;
    volume::WriteOptions options;
    bool writeState = false;
    SimulationState state;

    volume::ParticleView view() const {
        volume::ParticleView p;
        p.count = x.size();
        p.positions = x.empty() ? nullptr : x.front().data();
        p.velocities = v.empty() ? nullptr : v.front().data();
        p.densities = rho.data();
        p.ids = id.data();
        return p;
    }
};

/// Where the first process writes the frames (null on the others), and what goes in them.
struct FrameFiles {
    RunFolder* folder = nullptr;
    StatsLog* stats = nullptr;
    ObstacleOutput* obstacles = nullptr;
    std::string sceneJson; ///< checkpointSceneJson() of the scene, for the restart states
    bool points = true;    ///< write the particles' points file
    bool collision = true; ///< write the obstacles' `collision` level set
};

class FramePipeline {
public:
    /// Frames rasterised with @a raster and written with @a options into @a files.
    FramePipeline(const cluster::Processes& processes, const volume::RasterSettings& raster,
                  const volume::WriteOptions& options, FrameFiles files);
    /// Waits for the threads (what they threw is lost).
    ~FramePipeline() = default;
    FramePipeline(const FramePipeline&) = delete;
    FramePipeline& operator=(const FramePipeline&) = delete;

    /// The first process hands a frame to the writer thread, at most one frame behind.
    void submit(const std::shared_ptr<FrameJob>& job);
    /// On several processes (every one): rasterises the leaves of this process's slab from its
    /// particles and the halo they need (@a mine), in a thread of its own while the next frame
    /// is computed; then finishShares() of the frame before. The first process's @a job is
    /// written when the shares have met.
    void share(const std::shared_ptr<FrameJob>& job, Simulation::OutputShare mine);
    /// Gathers the shares of the frame being rasterised on the first process and submits it
    /// there (collective); nothing when none is.
    void finishShares();
    /// Waits for the frame being written; rethrows what the writer threw.
    void waitForWriter();

private:
    void write(const FrameJob& job);

    /// On several processes: the frame whose shares are being rasterised. Its shares are
    /// gathered by the main thread, at the same point on every process.
    struct Share {
        std::shared_ptr<volume::SharedRaster> grids; // the first process's
        std::string packed;                          // the others'
    };
    struct PendingShare {
        std::shared_ptr<FrameJob> job;
        std::future<Share> share;
    };

    const cluster::Processes& mProcesses;
    const volume::RasterSettings mRaster;
    const volume::WriteOptions mOptions;
    const FrameFiles mFiles;
    std::future<void> mWriting;
    std::unique_ptr<PendingShare> mPending; // waited for before mWriting
};

} // namespace sph::tools
