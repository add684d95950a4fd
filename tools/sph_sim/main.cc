/// sph_sim: runs a JSON scene and writes one sparse VDB frame per display frame.
///   sph_sim SCENE.json [-o DIR] [--frames N] [--threads N] [--set key.path=value ...]
#include "Progress.h"
#include "StatsLog.h"

#include "solver/SceneReader.h"
#include "solver/Simulation.h"
#include "volume/FrameWriter.h"

#include <sph/Version.h>

#include <CLI/CLI.hpp>
#include <tbb/global_control.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

std::string framePath(const fs::path& dir, const std::string& stem, int frame) {
    char num[16];
    std::snprintf(num, sizeof num, "_%04d.vdb", frame);
    return (dir / (stem + num)).string();
}

sph::volume::ParticleView viewOf(const sph::FluidParticles& f) {
    sph::volume::ParticleView v;
    v.count = f.size();
    v.positions = f.x.empty() ? nullptr : f.x.front().data();
    v.velocities = f.v.empty() ? nullptr : f.v.front().data();
    v.densities = f.rho.data();
    v.ids = f.id.data();
    return v;
}

} // namespace

int main(int argc, char** argv) {
    CLI::App app{"sph_sim: weakly compressible SPH with surface tension; writes one sparse "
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
    app.add_flag("-q,--quiet", quiet, "No progress bar");
    app.add_flag("--half", writeOptions.half, "Store float grids as 16-bit halves (smaller files)");
    app.add_flag("--no-surface", noSurface,
                 "Do not write the `surface` level set (the slowest grid to make)");
    app.add_flag("--no-points", noPoints, "Do not write the `points` PointDataGrid");
    app.add_flag("--no-vel", noVel, "Do not write the `vel` grid");
    float prune = 1e-3f;
    app.add_option("--prune", prune,
                   "Leave density voxels at or below this rho/rho0 inactive (smaller files; 0 "
                   "keeps every voxel within the kernel radius of a particle)")
        ->check(CLI::Range(0.0f, 0.5f))
        ->capture_default_str();
    app.add_flag("--print-scene-format", printFormat,
                 "Print the scene format reference (docs/scene-format.md) and exit");
    app.set_version_flag("--version", std::string("sph_sim ") + sph::kVersion);
    CLI11_PARSE(app, argc, argv);

    writeOptions.surface = !noSurface;
    writeOptions.points = !noPoints;
    writeOptions.velocity = !noVel;
    if (printFormat) {
        std::fputs(sph::sceneFormatMarkdown().c_str(), stdout);
        return 0;
    }
    if (scenePath.empty()) {
        std::fprintf(stderr, "sph_sim: no scene file given (see --help)\n");
        return 2;
    }

    std::unique_ptr<tbb::global_control> threadLimit;
    if (threads > 0)
        threadLimit = std::make_unique<tbb::global_control>(
            tbb::global_control::max_allowed_parallelism, threads);

    sph::Scene scene;
    try {
        if (frames > 0) sets.push_back("time.frames=" + std::to_string(frames));
        scene = sph::readScene(scenePath, sets);
    } catch (const sph::SceneError& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: %s\n", scenePath.c_str(), e.what());
        return 2;
    }

    const std::string stem = fs::path(scenePath).stem().string();
    try {
        const auto start = std::chrono::steady_clock::now();
        sph::Simulation sim(scene);
        fs::create_directories(outDir);
        sph::tools::StatsLog stats((fs::path(outDir) / (stem + ".stats.jsonl")).string());

        sph::volume::RasterSettings raster;
        raster.voxelSize = scene.voxelSize();
        raster.supportRadius = sim.supportRadius();
        raster.particleMass = sim.particleMass();
        raster.restDensity = scene.fluid.restDensity;
        raster.particleSpacing = scene.particleSpacing;
        raster.pruneBelow = prune;

        if (!quiet) {
            std::string models;
            for (const std::string& name : sim.forceNames()) models += " " + name;
            std::fprintf(stderr, "sph_sim: %s: %zu fluid and %zu boundary particles, %d frames at %g fps -> %s\n"
                         "sph_sim: forces:%s, pressure/tait (artificial viscosity %g)\n",
                         scenePath.c_str(), sim.fluid().size(), sim.boundary().size(),
                         scene.time.frames, scene.time.fps, outDir.c_str(), models.c_str(),
                         scene.fluid.artificialViscosity);
        }
        sph::tools::ProgressBar bar(scene.time.frames, !quiet);
        long totalSteps = 0;
        double simSeconds = 0.0;
        for (int f = 1; f <= scene.time.frames; ++f) {
            const sph::FrameStats s = sim.advanceFrame();
            totalSteps += s.substeps;
            simSeconds += s.wallSeconds;
            sph::volume::FrameMetadata meta;
            meta.frame = s.frame;
            meta.time = s.time;
            meta.fps = scene.time.fps;
            meta.sceneName = scene.name;
            const sph::volume::FrameSummary written = sph::volume::writeFrame(
                framePath(outDir, stem, s.frame), viewOf(sim.fluid()), raster, meta, writeOptions);
            stats.append(s, sim.fluid().size(), written.activeVoxels);
            bar.update(f, s.substeps, s.substeps * double(sim.fluid().size()) / s.wallSeconds);
        }
        bar.finish();
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::printf("sph_sim: %d frames (%.3f s simulated) in %s: %ld sub-steps, %.2fM fluid "
                    "particle-steps/s, %.1f wall s per simulated s; frames in %s\n",
                    scene.time.frames, sim.time(), sph::tools::ProgressBar::formatSeconds(wall).c_str(),
                    totalSteps, totalSteps * double(sim.fluid().size()) / simSeconds * 1e-6,
                    wall / sim.time(), outDir.c_str());
    } catch (const sph::SimulationError& e) {
        std::fprintf(stderr, "\nsph_sim: %s: simulation unstable: %s\n", scenePath.c_str(), e.what());
        return 3;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "\nsph_sim: %s: %s\n", scenePath.c_str(), e.what());
        return 1;
    }
    return 0;
}
