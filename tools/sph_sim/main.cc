/// sph_sim: runs a JSON scene and writes one sparse VDB frame per display frame.
///   sph_sim SCENE.json [-o DIR] [--frames N] [--threads N] [--set key.path=value ...]
///           [--resume [--force] | --overwrite] [--checkpoint-every N]
#include "ObstacleOutput.h"
#include "Progress.h"
#include "RunFolder.h"
#include "StatsLog.h"

#include "solver/Checkpoint.h"
#include "solver/SceneReader.h"
#include "solver/Simulation.h"
#include "volume/FrameWriter.h"

#include <cluster/Processes.h>
#include <sph/Version.h>

#include <CLI/CLI.hpp>
#include <tbb/global_control.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

/// Set by the first SIGINT or SIGTERM: the run stops after the frame it is computing, with
/// its restart state written. A second signal stops at once (the default action).
volatile std::sig_atomic_t gStopRequested = 0;

extern "C" void requestStop(int sig) {
    gStopRequested = 1;
    std::signal(sig, SIG_DFL);
}

/// What is written for one frame, taken from the simulation when the frame is complete, so
/// that it can be written while the solver computes the next one.
struct FrameJob {
    /// On several processes: the first process's share of the frame's grids, and the other
    /// processes' shares (packed), which the writer merges into it.
    std::shared_ptr<sph::volume::SharedRaster> rasterised;
    std::vector<std::string> otherShares;
    sph::FrameStats stats;
    std::vector<sph::Vec3> x, v;
    std::vector<float> rho;
    std::vector<std::uint32_t> id;
    sph::volume::FrameMetadata meta;
    sph::volume::WriteOptions options;
    bool writeState = false;
    sph::SimulationState state;

    sph::volume::ParticleView view() const {
        sph::volume::ParticleView p;
        p.count = x.size();
        p.positions = x.empty() ? nullptr : x.front().data();
        p.velocities = v.empty() ? nullptr : v.front().data();
        p.densities = rho.data();
        p.ids = id.data();
        return p;
    }
};

} // namespace

int main(int argc, char** argv) {
    CLI::App app{"sph_sim: SPH (weakly compressible or divergence-free) with surface tension; writes one sparse "
                 "OpenVDB file per frame (DIR/<scene stem>_0001.vdb, ...) and "
                 "DIR/<stem>.stats.jsonl"};
    std::string scenePath, outDir = "frames";
    int frames = 0, threads = 0;
    bool quiet = false, printFormat = false, noSurface = false, noPoints = false, noVel = false;
    sph::volume::WriteOptions writeOptions;
    std::vector<std::string> sets;
    app.add_option("scene", scenePath, "Scene file (JSON, see docs/scene-format.md)");
    app.add_option("-o,--output", outDir, "Output folder for the frames")->capture_default_str();
    app.add_option("--frames", frames, "Number of frames (overrides time.frames)")
        ->check(CLI::Range(1, 1000000));
    app.add_option("--threads", threads, "Worker threads (default: all cores)")
        ->check(CLI::Range(1, 1024));
    app.add_option("--set", sets, "Override a scene value, e.g. --set fluid.viscosity=0.005")
        ->take_all();
    bool resume = false, overwrite = false, force = false;
    int checkpointEvery = 1;
    auto* resumeFlag = app.add_flag(
        "--resume", resume,
        "Continue the run in DIR from its newest valid restart state (frames after it are "
        "written again); starts from frame 1 when DIR holds nothing of this scene");
    app.add_flag("--overwrite", overwrite,
                 "Delete this scene's frames, restart states and statistics in DIR, then run")
        ->excludes(resumeFlag);
    app.add_flag("--force", force,
                 "With --resume: continue even though the scene changed since the state was "
                 "written")
        ->needs(resumeFlag);
    app.add_option("--checkpoint-every", checkpointEvery,
                   "Write a restart state DIR/<stem>_NNNN.state every N frames (0: never); the "
                   "newest two are kept")
        ->check(CLI::Range(0, 1000000))
        ->capture_default_str();
    app.add_flag("-q,--quiet", quiet, "No progress bar");
    app.add_flag("--half", writeOptions.half, "Store float grids as 16-bit halves (smaller files)");
    app.add_flag("--no-surface", noSurface,
                 "Do not write the `surface` level set (the slowest grid to make)");
    app.add_flag("--no-points", noPoints,
                 "Do not write the particles' `points` PointDataGrid (DIR/points/<stem>_NNNN.vdb)");
    app.add_flag("--no-vel", noVel, "Do not write the `vel` grid");
    bool noCollision = false;
    app.add_flag("--no-collision", noCollision,
                 "Do not write the obstacles' `collision` level set into the frames (their "
                 "meshes DIR/<stem>_obstacles*.ply are still written)");
    float prune = 1e-3f;
    app.add_option("--prune", prune,
                   "Leave density voxels at or below this rho/rho0 inactive (smaller files; 0 "
                   "keeps every voxel within the kernel radius of a particle)")
        ->check(CLI::Range(0.0f, 0.5f))
        ->capture_default_str();
    app.add_flag("--print-scene-format", printFormat,
                 "Print the scene format reference (docs/scene-format.md) and exit");
    app.set_version_flag("--version", std::string("sph_sim ") + sph::kVersion);
    // Under mpirun every process runs its slab of the fluid (docs/parallel.md); the first one
    // alone reads and writes the run's folder and speaks.
    std::optional<sph::cluster::Processes> processes;
    try {
        processes.emplace(argc, argv);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "sph_sim: %s\n", e.what());
        return 1;
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return processes->first() ? app.exit(e) : e.get_exit_code();
    }
    const bool lead = processes->first();
    quiet = quiet || !lead;

    writeOptions.surface = !noSurface;
    writeOptions.velocity = !noVel;
    if (printFormat) {
        if (lead) std::fputs(sph::sceneFormatMarkdown().c_str(), stdout);
        return 0;
    }
    if (scenePath.empty()) {
        if (lead) std::fprintf(stderr, "sph_sim: no scene file given (see --help)\n");
        return 2;
    }

    if (threads == 0) threads = processes->defaultThreads();
    std::unique_ptr<tbb::global_control> threadLimit;
    if (threads > 0)
        threadLimit = std::make_unique<tbb::global_control>(
            tbb::global_control::max_allowed_parallelism, threads);

    // Until the simulation starts every process meets the same errors: the first says them.
    sph::Scene scene;
    try {
        if (frames > 0) sets.push_back("time.frames=" + std::to_string(frames));
        scene = sph::readScene(scenePath, sets);
        for (const std::string& w : scene.warnings)
            if (lead) std::fprintf(stderr, "sph_sim: warning: %s\n", w.c_str());
    } catch (const sph::SceneError& e) {
        if (lead) std::fprintf(stderr, "%s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        if (lead) std::fprintf(stderr, "%s: %s\n", scenePath.c_str(), e.what());
        return 2;
    }

    const std::string stem = fs::path(scenePath).stem().string();
    std::optional<sph::Simulation> simulation;
    try {
        simulation.emplace(scene, &*processes); // allocates; nothing is written before this
    } catch (const std::invalid_argument& e) {
        if (lead) std::fprintf(stderr, "sph_sim: %s: %s\n", scenePath.c_str(), e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "\nsph_sim: %s: %s\n", scenePath.c_str(), e.what());
        if (processes->distributed()) processes->abort(1);
        return 1;
    }
    sph::Simulation& sim = *simulation;
    try {
        const auto start = std::chrono::steady_clock::now();
        const std::string sceneJson = sph::checkpointSceneJson(scene);
        // The first process's view of the folder: the lock, what is there, what to resume.
        std::unique_ptr<sph::tools::RunLock> lock;
        std::unique_ptr<sph::tools::RunFolder> folderHeld;
        int status = -1;         // the first process's verdict: -1 go on, else the exit status
        std::string resumeState; // the restart state to continue from
        if (lead) {
            fs::create_directories(outDir);
            lock = std::make_unique<sph::tools::RunLock>(outDir, stem);
            folderHeld = std::make_unique<sph::tools::RunFolder>(outDir, stem);
            sph::tools::RunFolder& folder = *folderHeld;
            folder.removeTemporaries(); // left by a killed run; we hold the lock
            if (overwrite) {
                if (!folder.empty() && !quiet)
                    std::fprintf(stderr, "sph_sim: --overwrite: deleting %s of %s in %s\n",
                                 folder.describe().c_str(), stem.c_str(), outDir.c_str());
                folder.removeOutputs();
            } else if (resume) {
                const std::vector<int> states = folder.states();
                for (auto it = states.rbegin(); it != states.rend() && resumeState.empty() &&
                                                status < 0;
                     ++it) {
                    sph::Checkpoint c;
                    try {
                        c = sph::readCheckpoint(folder.statePath(*it));
                    } catch (const sph::CheckpointError& e) {
                        std::fprintf(stderr, "sph_sim: warning: %s; trying an older state\n",
                                     e.what());
                        continue;
                    }
                    const std::string changes = sph::describeSceneChanges(c.sceneJson, sceneJson);
                    if (!changes.empty() && !force) {
                        std::fprintf(stderr,
                                     "sph_sim: %s: the scene changed since %s was written:\n%s"
                                     "sph_sim: resuming would mix two simulations; --force "
                                     "resumes anyway, --overwrite starts again\n",
                                     scenePath.c_str(), folder.statePath(*it).c_str(),
                                     changes.c_str());
                        status = 2;
                        break;
                    }
                    if (c.version != sph::kVersion && !quiet)
                        std::fprintf(stderr, "sph_sim: warning: %s was written by sphvdb %s, "
                                     "this is %s: the continuation may differ from an "
                                     "uninterrupted run\n",
                                     folder.statePath(*it).c_str(), c.version.c_str(),
                                     sph::kVersion);
                    if (c.state.frame >= scene.time.frames) {
                        folder.pruneStates(c.state.frame, 2); // a kill may have come before it
                        std::printf("sph_sim: %s: nothing to do, the run in %s is complete "
                                    "(restart state at frame %d of %d)\n",
                                    scenePath.c_str(), outDir.c_str(), c.state.frame,
                                    scene.time.frames);
                        status = 0;
                        break;
                    }
                    resumeState = folder.statePath(*it);
                }
                if (status < 0 && resumeState.empty()) {
                    if (!folder.empty()) {
                        std::fprintf(stderr, "sph_sim: %s: cannot resume: %s holds %s of %s but "
                                     "no valid restart state; --overwrite starts again\n",
                                     scenePath.c_str(), outDir.c_str(),
                                     folder.describe().c_str(), stem.c_str());
                        status = 2;
                    } else if (!quiet) {
                        std::fprintf(stderr, "sph_sim: nothing to resume in %s; starting at "
                                     "frame 1\n", outDir.c_str());
                    }
                }
            } else if (!folder.empty()) {
                std::fprintf(stderr, "sph_sim: %s: %s already holds %s of %s; --resume "
                             "continues that run, --overwrite deletes it and starts again, -o "
                             "chooses another folder\n",
                             scenePath.c_str(), outDir.c_str(), folder.describe().c_str(),
                             stem.c_str());
                status = 2;
            }
        }
        status = processes->max(status);
        if (status >= 0) return status;
        resumeState = processes->broadcast(resumeState);

        int firstFrame = 1;
        if (!resumeState.empty()) {
            // Every process reads the state and keeps its slab of it.
            try {
                sim.restore(sph::readCheckpoint(resumeState).state);
            } catch (const std::invalid_argument& e) {
                if (lead)
                    std::fprintf(stderr, "sph_sim: %s: cannot resume from %s: %s\n",
                                 scenePath.c_str(), resumeState.c_str(), e.what());
                return 2;
            }
            firstFrame = sim.frame() + 1;
            if (lead) {
                const std::vector<int> missing = folderHeld->missingFrames(sim.frame());
                if (!missing.empty())
                    std::fprintf(stderr, "sph_sim: warning: %zu frames before the restart state "
                                 "are missing from %s (the first: %d); they are not written "
                                 "again\n", missing.size(), outDir.c_str(), missing.front());
                folderHeld->removeAfter(sim.frame());
                if (!quiet)
                    std::fprintf(stderr, "sph_sim: resuming %s at frame %d (t = %g s)\n",
                                 stem.c_str(), firstFrame, sim.time());
            }
        }
        std::unique_ptr<sph::tools::StatsLog> stats;
        if (lead)
            stats = std::make_unique<sph::tools::StatsLog>(folderHeld->statsPath(),
                                                            firstFrame - 1);

        sph::volume::RasterSettings raster;
        raster.voxelSize = scene.voxelSize();
        raster.supportRadius = sim.supportRadius();
        raster.particleMass = sim.particleMass();
        raster.restDensity = scene.fluid.restDensity;
        raster.particleSpacing = scene.particleSpacing;
        raster.pruneBelow = prune;
        raster.kernel = scene.output.surfaceKernel == sph::SurfaceKernel::Anisotropic
                            ? sph::volume::SurfaceKernel::Anisotropic
                            : sph::volume::SurfaceKernel::Isotropic;
        // The scene table's defaults (solver/, which cannot see volume/) are the library's.
        static_assert(sph::OutputSettings{}.anisotropyRadius ==
                          sph::volume::AnisotropySettings{}.radiusFactor &&
                      sph::OutputSettings{}.anisotropySmoothing ==
                          sph::volume::AnisotropySettings{}.smoothing &&
                      sph::OutputSettings{}.anisotropyInflation ==
                          sph::volume::AnisotropySettings{}.inflation &&
                      sph::OutputSettings{}.anisotropyMaxStretch ==
                          sph::volume::AnisotropySettings{}.maxStretch,
                      "output.anisotropy* defaults differ from volume::AnisotropySettings");
        raster.anisotropy.radiusFactor = scene.output.anisotropyRadius;
        raster.anisotropy.smoothing = scene.output.anisotropySmoothing;
        raster.anisotropy.inflation = scene.output.anisotropyInflation;
        raster.anisotropy.maxStretch = scene.output.anisotropyMaxStretch;
        // On several processes: how far beyond its slab a process needs the particles.
        const sph::volume::ShareReach reach = sph::volume::shareReach(raster);
        // The anisotropic `surface` moved out by the flat-surface shift, so it keeps the volume.
        writeOptions.surfaceOffset =
            sph::volume::flatSurfaceShift(raster, sph::volume::FrameMetadata{}.isoValue);

        if (!quiet) {
            std::string models;
            for (const std::string& name : sim.forceNames()) models += " " + name;
            std::string pressure = sim.pressureSolverName();
            char visc[64];
            std::snprintf(visc, sizeof visc, " (artificial viscosity %g)",
                          scene.fluid.artificialViscosity);
            pressure += visc;
            std::fprintf(stderr, "sph_sim: %s: %zu fluid and %zu boundary particles, %d frames at %g fps -> %s%s\n"
                         "sph_sim: forces:%s, %s, kernels %s\n",
                         scenePath.c_str(), sim.particleCount(), sim.boundary().size(),
                         scene.time.frames, scene.time.fps, outDir.c_str(),
                         processes->distributed()
                             ? (", " + std::to_string(processes->size()) + " processes").c_str()
                             : "",
                         models.c_str(), pressure.c_str(), sph::kernelName(scene.kernelType));
        }
        // The obstacles' mesh beside the frames (written again by a run from frame 1).
        std::unique_ptr<sph::tools::ObstacleOutput> obstacles;
        std::unique_ptr<sph::tools::ProgressBar> bar;
        if (lead) {
            obstacles = std::make_unique<sph::tools::ObstacleOutput>(scene, raster.voxelSize);
            obstacles->writeStill(*folderHeld, firstFrame == 1);
            if (!noPoints) folderHeld->createPointsFolder();
            bar = std::make_unique<sph::tools::ProgressBar>(scene.time.frames, !quiet,
                                                            firstFrame - 1);
        }
        std::signal(SIGINT, requestStop);
        std::signal(SIGTERM, requestStop);
        long totalSteps = 0;
        double simSeconds = 0.0;
        // Frames are written in a thread of their own while the solver computes the next
        // frame, at most one frame behind. Per frame the order stays obstacle mesh, frame,
        // statistics, then restart state, and frame after frame: a kill between them leaves a
        // state that is older than the newest frame, and resuming rewrites that frame (and
        // its obstacle mesh) identically. A write that fails stops the run at the next frame.
        std::future<void> writing;
        auto write = [&](const FrameJob& job) {
            for (const std::string& share : job.otherShares) job.rasterised->merge(share);
            const sph::volume::FrameSummary written = sph::volume::writeFrame(
                folderHeld->framePath(job.stats.frame), job.view(), raster, job.meta,
                job.options, job.rasterised.get());
            stats->append(job.stats, job.x.size(), written.activeVoxels);
            if (job.writeState) {
                sph::writeCheckpoint(folderHeld->statePath(job.stats.frame),
                                     sph::Checkpoint{job.state, sceneJson, sph::kVersion});
                folderHeld->addState(job.stats.frame);
                folderHeld->pruneStates(job.stats.frame, 2);
            }
        };
        auto waitForWriter = [&] {
            if (writing.valid()) writing.get(); // rethrows what the writer threw
        };
        // The first process hands a frame to the writer thread, at most one frame behind.
        auto submit = [&](const std::shared_ptr<FrameJob>& job) {
            waitForWriter();
            job->options = writeOptions;
            job->options.collision = obstacles->atFrame(job->stats.frame, job->stats.time,
                                                        *folderHeld, !noCollision);
            if (!noPoints) job->options.pointsPath = folderHeld->pointsPath(job->stats.frame);
            writing = std::async(std::launch::async, [job, &write] { write(*job); });
        };
        // On several processes: the frame whose shares are being rasterised. Its shares are
        // gathered by the main thread, at the same point on every process.
        struct Share {
            std::shared_ptr<sph::volume::SharedRaster> grids; // the first process's
            std::string packed;                               // the others'
        };
        struct PendingShare {
            std::shared_ptr<FrameJob> job;
            std::future<Share> share;
        };
        std::unique_ptr<PendingShare> pending;
        auto finishShares = [&] {
            if (!pending) return;
            Share share = pending->share.get(); // rethrows what the rasterising threw
            std::vector<std::string> shares = processes->gather(share.packed);
            if (lead) {
                pending->job->rasterised = share.grids;
                pending->job->otherShares.assign(std::make_move_iterator(shares.begin() + 1),
                                                 std::make_move_iterator(shares.end()));
                submit(pending->job);
            }
            pending.reset();
        };
        for (int f = firstFrame; f <= scene.time.frames; ++f) {
            const sph::FrameStats s = sim.advanceFrame();
            totalSteps += s.substeps;
            simSeconds += s.wallSeconds;
            // Every process stops at the same frame (a signal may reach them apart).
            const bool stopping =
                processes->max(int(gStopRequested != 0)) != 0 && s.frame < scene.time.frames;
            const bool writeState = checkpointEvery > 0 && (s.frame % checkpointEvery == 0 ||
                                                            s.frame == scene.time.frames ||
                                                            stopping);
            sph::SimulationState state;
            if (writeState) state = sim.state(); // gathered on the first process
            auto job = std::make_shared<FrameJob>();
            if (lead) { // on several processes, the whole fluid is gathered on the first
                const sph::FluidParticles& all = sim.output();
                job->x = all.x;
                job->v = all.v;
                job->rho = all.rho;
                job->id = all.id;
            }
            if (lead) {
                job->stats = s;
                job->meta.frame = s.frame;
                job->meta.time = s.time;
                job->meta.fps = scene.time.fps;
                job->meta.sceneName = scene.name;
                job->writeState = writeState;
                job->state = std::move(state);
                bar->update(f, s.substeps, s.substeps * double(sim.particleCount()) / s.wallSeconds);
            }
            if (!processes->distributed()) {
                submit(job);
            } else {
                // Each process rasterises the leaves of its slab from its particles and the
                // halo they need, in a thread of its own while the next frame is computed;
                // the shares meet on the first process a frame later (finishShares), which
                // then writes the frame.
                auto slab = std::make_shared<FrameJob>();
                sph::Simulation::OutputShare mine = sim.outputShare(reach.below, reach.above);
                slab->x = std::move(mine.particles.x);
                slab->v = std::move(mine.particles.v);
                slab->rho = std::move(mine.particles.rho);
                slab->id = std::move(mine.particles.id);
                sph::volume::RasterSettings share = raster;
                share.shareAxis = mine.axis;
                share.shareFrom = mine.from;
                share.shareTo = mine.to;
                const bool velocity = writeOptions.velocity, first = lead;
                std::future<Share> rasterising =
                    std::async(std::launch::async, [slab, share, velocity, first] {
                        Share out;
                        out.grids = std::make_shared<sph::volume::SharedRaster>(
                            slab->view(), share, velocity);
                        if (!first) out.packed = out.grids->pack(); // the first keeps its own
                        return out;
                    });
                finishShares();
                pending = std::make_unique<PendingShare>();
                pending->job = job;
                pending->share = std::move(rasterising);
            }
            if (stopping) {
                finishShares();
                if (!lead) return 130;
                waitForWriter();
                bar->finish();
                if (checkpointEvery > 0)
                    std::fprintf(stderr, "sph_sim: interrupted after frame %d of %d; its frame and "
                                 "restart state are complete; continue with: sph_sim %s -o %s "
                                 "--resume\n", s.frame, scene.time.frames, scenePath.c_str(),
                                 outDir.c_str());
                else
                    std::fprintf(stderr, "sph_sim: interrupted after frame %d of %d (no restart "
                                 "states with --checkpoint-every 0)\n", s.frame, scene.time.frames);
                return 130;
            }
        }
        finishShares();
        // How long each process waited for the others (and moved data): the imbalance.
        std::string waited;
        if (processes->distributed()) {
            std::vector<double> each(static_cast<std::size_t>(processes->size()), 0.0);
            each[static_cast<std::size_t>(processes->rank())] = processes->waitedSeconds();
            each = processes->sum(each);
            waited = "; processes waiting for each other";
            for (std::size_t r = 0; r < each.size(); ++r) {
                char text[32];
                std::snprintf(text, sizeof text, "%s %.1f s", r ? "," : "", each[r]);
                waited += text;
            }
        }
        if (!lead) return 0;
        waitForWriter();
        bar->finish();
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const double simulated = sim.time() - (firstFrame - 1) / scene.time.fps;
        // An iterative pressure solver says how hard it worked.
        const sph::SolverCounters solver = sim.pressureCounters();
        char iterations[128] = "";
        if (solver.pressureSolves > 0)
            std::snprintf(iterations, sizeof iterations,
                          " (%.1f pressure and %.1f divergence iterations each)",
                          solver.meanPressureIterations(), solver.meanDivergenceIterations());
        std::printf("sph_sim: %d frames (%.3f s simulated) in %s: %ld sub-steps%s, %.2fM fluid "
                    "particle-steps/s, %.1f wall s per simulated s%s; frames in %s\n",
                    scene.time.frames - firstFrame + 1, simulated,
                    sph::tools::ProgressBar::formatSeconds(wall).c_str(), totalSteps, iterations,
                    totalSteps * double(sim.particleCount()) / simSeconds * 1e-6,
                    wall / simulated, waited.c_str(), outDir.c_str());
    } catch (const sph::SimulationError& e) {
        // Thrown by every process alike (the checks count the whole fluid).
        if (lead)
            std::fprintf(stderr, "\nsph_sim: %s: simulation unstable: %s\n", scenePath.c_str(),
                         e.what());
        return 3;
    } catch (const std::exception& e) {
        // This process's own failure (a write, a lock, memory): on several processes the
        // others would wait for it forever, so it stops them all.
        std::fprintf(stderr, "\nsph_sim: %s%s%s: %s\n", scenePath.c_str(),
                     processes->distributed() ? ", " : "", processes->label().c_str(), e.what());
        if (processes->distributed()) processes->abort(1);
        return 1;
    }
    return 0;
}
