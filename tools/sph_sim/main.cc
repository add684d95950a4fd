/// sph_sim: runs a JSON scene and writes one sparse VDB frame per display frame.
///   sph_sim SCENE.json [-o DIR] [--frames N] [--threads N] [--set key.path=value ...]
///           [--resume [--force] | --overwrite] [--checkpoint-every N]
/// The run is sph::tools::SimRun (SimRun.h); this file reads the command line and turns what
/// the run throws into messages and exit statuses.
#include "SimRun.h"

#include "solver/SceneReader.h"

#include <cluster/Processes.h>
#include <sph/Version.h>

#include <CLI/CLI.hpp>

#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>

namespace {

using sph::cluster::Processes;
using sph::tools::SimOptions;
using sph::tools::SimRun;

/// The options of the command line, into @a o.
void addOptions(CLI::App& app, SimOptions& o, bool& printFormat) {
    app.add_option("scene", o.scenePath, "Scene file (JSON, see docs/scene-format.md)");
    app.add_option("-o,--output", o.outDir, "Output folder for the frames")->capture_default_str();
    app.add_option("--frames", o.frames, "Number of frames (overrides time.frames)")
        ->check(CLI::Range(1, 1000000));
    app.add_option("--threads", o.threads, "Worker threads (default: all cores)")
        ->check(CLI::Range(1, 1024));
    app.add_option("--set", o.sets, "Override a scene value, e.g. --set fluid.viscosity=0.005")
        ->take_all();
    auto* resumeFlag = app.add_flag(
        "--resume", o.resume,
        "Continue the run in DIR from its newest valid restart state (frames after it are "
        "written again); starts from frame 1 when DIR holds nothing of this scene");
    app.add_flag("--overwrite", o.overwrite,
                 "Delete this scene's frames, restart states and statistics in DIR, then run")
        ->excludes(resumeFlag);
    app.add_flag("--force", o.force,
                 "With --resume: continue even though the scene changed since the state was "
                 "written")
        ->needs(resumeFlag);
    app.add_option("--checkpoint-every", o.checkpointEvery,
                   "Write a restart state DIR/<stem>_NNNN.state every N frames (0: never); the "
                   "newest two are kept")
        ->check(CLI::Range(0, 1000000))
        ->capture_default_str();
    app.add_flag("-q,--quiet", o.quiet, "No progress bar");
    app.add_flag("--half", o.half, "Store float grids as 16-bit halves (smaller files)");
    app.add_flag("--no-surface", o.noSurface,
                 "Do not write the `surface` level set (the slowest grid to make)");
    app.add_flag("--no-points", o.noPoints,
                 "Do not write the particles' `points` PointDataGrid (DIR/points/<stem>_NNNN.vdb)");
    app.add_flag("--no-vel", o.noVel, "Do not write the `vel` grid");
    app.add_flag("--no-collision", o.noCollision,
                 "Do not write the obstacles' `collision` level set into the frames (their "
                 "meshes DIR/<stem>_obstacles*.ply are still written)");
    app.add_option("--prune", o.prune,
                   "Leave density voxels at or below this rho/rho0 inactive (smaller files; 0 "
                   "keeps every voxel within the kernel radius of a particle)")
        ->check(CLI::Range(0.0f, 0.5f))
        ->capture_default_str();
    app.add_flag("--print-scene-format", printFormat,
                 "Print the scene format reference (docs/scene-format.md) and exit");
    app.set_version_flag("--version", std::string("sph_sim ") + sph::kVersion);
}

/// Reads the scene and samples it: 0 when the run can go on, else the exit status.
int prepare(SimRun& run, const Processes& processes, const std::string& scenePath) {
    // Until the simulation starts every process meets the same errors: the first says them.
    const bool lead = processes.first();
    try {
        run.readScene();
    } catch (const sph::SceneError& e) {
        if (lead)
            std::fprintf(stderr, "%s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        if (lead)
            std::fprintf(stderr, "%s: %s\n", scenePath.c_str(), e.what());
        return 2;
    }
    try {
        run.setUp(); // allocates; nothing is written before this
    } catch (const std::invalid_argument& e) {
        if (lead)
            std::fprintf(stderr, "sph_sim: %s: %s\n", scenePath.c_str(), e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "\nsph_sim: %s: %s\n", scenePath.c_str(), e.what());
        if (processes.distributed())
            processes.abort(1);
        return 1;
    }
    return 0;
}

/// Runs the frames: the exit status.
int runFrames(SimRun& run, const Processes& processes, const std::string& scenePath) {
    const bool lead = processes.first();
    try {
        switch (run.run()) {
        case SimRun::Outcome::Complete:
        case SimRun::Outcome::NothingToDo:
            return 0;
        case SimRun::Outcome::Interrupted:
            return 130;
        }
    } catch (const sph::tools::RunRefused& e) {
        if (lead)
            std::fprintf(stderr, "sph_sim: %s: %s\n", scenePath.c_str(), e.what());
        return 2;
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
                     processes.distributed() ? ", " : "", processes.label().c_str(), e.what());
        if (processes.distributed())
            processes.abort(1);
        return 1;
    }
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    CLI::App app{"sph_sim: SPH (weakly compressible or divergence-free) with surface tension; "
                 "writes one sparse "
                 "OpenVDB file per frame (DIR/<scene stem>_0001.vdb, ...) and "
                 "DIR/<stem>.stats.jsonl"};
    SimOptions options;
    bool printFormat = false;
    addOptions(app, options, printFormat);
    // Under mpirun every process runs its slab of the fluid (docs/parallel.md); the first one
    // alone reads and writes the run's folder and speaks.
    std::optional<Processes> processes;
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
    if (printFormat) {
        if (lead)
            std::fputs(sph::sceneFormatMarkdown().c_str(), stdout);
        return 0;
    }
    if (options.scenePath.empty()) {
        if (lead)
            std::fprintf(stderr, "sph_sim: no scene file given (see --help)\n");
        return 2;
    }
    SimRun run(options, *processes); // limits the threads while it lives
    if (const int status = prepare(run, *processes, options.scenePath))
        return status;
    return runFrames(run, *processes, options.scenePath);
}
