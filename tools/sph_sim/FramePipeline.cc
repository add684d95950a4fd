#include "FramePipeline.h"

#include "solver/Checkpoint.h"

#include <sph/Version.h>

#include <iterator>

namespace sph::tools {

FramePipeline::FramePipeline(const cluster::Processes& processes,
                             const volume::RasterSettings& raster,
                             const volume::WriteOptions& options, FrameFiles files)
    : mProcesses(processes), mRaster(raster), mOptions(options), mFiles(std::move(files)) {}

void FramePipeline::write(const FrameJob& job) {
    for (const std::string& share : job.otherShares)
        job.rasterised->merge(share);
    const volume::FrameSummary written =
        volume::writeFrame(mFiles.folder->framePath(job.stats.frame), job.view(), mRaster, job.meta,
                           job.options, job.rasterised.get());
    mFiles.stats->append(job.stats, job.x.size(), written.activeVoxels);
    if (job.writeState) {
        writeCheckpoint(mFiles.folder->statePath(job.stats.frame),
                        Checkpoint{job.state, mFiles.sceneJson, kVersion});
        mFiles.folder->addState(job.stats.frame);
        mFiles.folder->pruneStates(job.stats.frame, 2);
    }
}

void FramePipeline::waitForWriter() {
    if (mWriting.valid())
        mWriting.get(); // rethrows what the writer threw
}

void FramePipeline::submit(const std::shared_ptr<FrameJob>& job) {
    waitForWriter();
    job->options = mOptions;
    job->options.collision = mFiles.obstacles->atFrame(job->stats.frame, job->stats.time,
                                                       *mFiles.folder, mFiles.collision);
    if (mFiles.points)
        job->options.pointsPath = mFiles.folder->pointsPath(job->stats.frame);
    mWriting = std::async(std::launch::async, [job, this] { write(*job); });
}

void FramePipeline::share(const std::shared_ptr<FrameJob>& job, Simulation::OutputShare mine) {
    auto slab = std::make_shared<FrameJob>();
    slab->x = std::move(mine.particles.x);
    slab->v = std::move(mine.particles.v);
    slab->rho = std::move(mine.particles.rho);
    slab->id = std::move(mine.particles.id);
    volume::RasterSettings share = mRaster;
    share.shareAxis = mine.axis;
    share.shareFrom = mine.from;
    share.shareTo = mine.to;
    const bool velocity = mOptions.velocity, first = mProcesses.first();
    std::future<Share> rasterising = std::async(std::launch::async, [slab, share, velocity, first] {
        Share out;
        out.grids = std::make_shared<volume::SharedRaster>(slab->view(), share, velocity);
        if (!first)
            out.packed = out.grids->pack(); // the first keeps its own
        return out;
    });
    finishShares();
    mPending = std::make_unique<PendingShare>();
    mPending->job = job;
    mPending->share = std::move(rasterising);
}

void FramePipeline::finishShares() {
    if (!mPending)
        return;
    Share share = mPending->share.get(); // rethrows what the rasterising threw
    std::vector<std::string> shares = mProcesses.gather(share.packed);
    if (mProcesses.first()) {
        mPending->job->rasterised = share.grids;
        mPending->job->otherShares.assign(std::make_move_iterator(shares.begin() + 1),
                                          std::make_move_iterator(shares.end()));
        submit(mPending->job);
    }
    mPending.reset();
}

} // namespace sph::tools
