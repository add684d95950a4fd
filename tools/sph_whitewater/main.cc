// sph_whitewater: the frames of a run (their points files) -> spray, foam and bubble
// particles, one PLY point cloud a frame and whitewater.jsonl. See docs/surfacing.md.
#include <geometry/Errors.h>
#include <geometry/OptionText.h>
#include <sph/Version.h>
#include <surfacing/Errors.h>
#include <surfacing/FrameNames.h>
#include <volume/Errors.h>
#include <volume/Points.h>
#include <whitewater/Whitewater.h>

#include <CLI/CLI.hpp>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace ww = sph::whitewater;
namespace fs = std::filesystem;

namespace {


void writeAtomically(const std::string& path, const std::string& text) {
    const std::string tmp = path + ".tmp." + std::to_string(::getpid());
    {
        std::ofstream out(tmp, std::ios::trunc);
        out << text;
        out.flush();
        if (!out)
            throw ww::WhitewaterError(path + ": cannot be written");
    }
    fs::rename(tmp, path);
}

} // namespace

int main(int argc, char** argv) {
    CLI::App app{"sph_whitewater: spray, foam and bubbles from a run's frames (Ihmsen et al. "
                 "2012), one PLY point cloud a frame", "sph_whitewater"};
    app.set_version_flag("--version", std::string("sph_whitewater ") + sph::kVersion);
    std::vector<std::string> args;
    std::string outDir;
    int threads = 0;
    std::string container;
    ww::Settings s;
    app.add_option("frames", args, "frame files (sph_sim's, with their points/ folder), "
                                   "folders or {}/%04d patterns, in time order")
        ->required();
    app.add_option("-o,--output", outDir, "output folder")->required();
    app.add_option("--threads", threads, "worker threads (0: all cores)")
        ->check(CLI::Range(0, 1024));
    app.add_option("--trapped-air-rate", s.trappedAirRate,
                   "particles a second a fluid particle emits at full trapped-air potential")
        ->check(CLI::Range(0.0f, 1e5f))
        ->capture_default_str();
    app.add_option("--wave-crest-rate", s.waveCrestRate,
                   "particles a second a fluid particle emits at full wave-crest potential")
        ->check(CLI::Range(0.0f, 1e5f))
        ->capture_default_str();
    std::string trappedAir, waveCrest, kinetic;
    app.add_option("--trapped-air", trappedAir,
                   "LO,HI: the trapped-air potential's clamping range, m/s (default 2,8)");
    app.add_option("--wave-crest", waveCrest,
                   "LO,HI: the wave-crest potential's clamping range (default 1,4)");
    app.add_option("--kinetic-energy", kinetic,
                   "LO,HI: the kinetic energy's clamping range, J/kg (default 0.5,5)");
    app.add_option("--foam-lifetime", s.foamLifetime, "seconds a foam particle lives (at most)")
        ->check(CLI::Range(1e-3f, 1e4f))
        ->capture_default_str();
    app.add_option("--seed", s.seed, "seed of the random numbers")->capture_default_str();
    app.add_option("--container", container,
                   "SCENE.json or MINX,MINY,MINZ,MAXX,MAXY,MAXZ: particles leaving the box are "
                   "removed (default: each frame's fluid box grown by half its largest side)");
    CLI11_PARSE(app, argc, argv);

    try {
        auto range = [](const std::string& flag, const std::string& text, ww::Clamp& c) {
            if (text.empty())
                return;
            try {
                const std::vector<float> v = sph::geometry::parseNumbers(text, flag, 2, 2);
                c = {v[0], v[1]};
            } catch (const sph::geometry::GeometryError& e) {
                throw ww::WhitewaterError(e.what());
            }
        };
        range("--trapped-air", trappedAir, s.trappedAir);
        range("--wave-crest", waveCrest, s.waveCrest);
        range("--kinetic-energy", kinetic, s.kineticEnergy);
        std::optional<tbb::global_control> limit;
        if (threads > 0)
            limit.emplace(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
        std::optional<sph::Box> box;
        if (!container.empty()) {
            try {
                box = sph::geometry::parseContainer(container, "--container");
            } catch (const sph::geometry::GeometryError& e) {
                throw ww::WhitewaterError(e.what());
            }
        }
        const std::vector<std::string> frames = sph::surfacing::expandFrameArguments(args);
        fs::create_directories(outDir);
        std::unique_ptr<ww::Simulator> sim;
        std::string stats;
        double prevTime = 0.0;
        std::size_t written = 0;
        for (std::size_t f = 0; f < frames.size(); ++f) {
            const std::string points = sph::surfacing::pointsPathFor(frames[f]);
            if (!fs::exists(points))
                throw sph::volume::IoError(frames[f] + ": its points file " + points +
                                           " does not exist (was the run made with --no-points?)");
            const sph::volume::PointsFile p = sph::volume::readPointsFile(points);
            if (p.velocities.size() != p.positions.size())
                throw sph::volume::IoError(points + ": the points have no velocity v");
            if (!(p.supportRadius > 0.0f && p.particleSpacing > 0.0f))
                throw sph::volume::IoError(points + ": no supportRadius or particleSpacing "
                                                    "metadata (not a points file of sph_sim)");
            if (!sim) {
                s.supportRadius = p.supportRadius;
                s.emitRadius = 0.5f * p.particleSpacing;
                sim = std::make_unique<ww::Simulator>(s);
            }
            if (box) {
                sim->setBounds(box->min.data(), box->max.data());
            } else if (!p.ids.empty()) {
                sph::Box b = sph::Box::empty();
                for (std::size_t i = 0; i < p.ids.size(); ++i)
                    b.add(sph::Vec3(p.positions[3 * i], p.positions[3 * i + 1],
                                    p.positions[3 * i + 2]));
                b = b.expanded(std::max(4.0f * s.supportRadius, 0.5f * (b.max - b.min).maxCoeff()));
                sim->setBounds(b.min.data(), b.max.data());
            }
            double dt = f == 0 ? (p.fps > 0.0 ? 1.0 / p.fps : 0.0) : p.time - prevTime;
            if (!(dt > 0.0))
                throw sph::volume::IoError(frames[f] + ": its time " + std::to_string(p.time) +
                                           " s does not follow the previous frame's");
            prevTime = p.time;
            const ww::Fluid fluid{p.ids.size(), p.positions.data(), p.velocities.data(),
                                  p.ids.data()};
            const ww::StepCounts c = sim->advance(fluid, dt, f);
            const std::string out =
                (fs::path(outDir) / fs::path(frames[f]).stem()).string() + ".ply";
            ww::writePointCloud(out, sim->particles());
            ++written;
            char line[320];
            std::snprintf(line, sizeof line,
                          "{\"frame\": \"%s\", \"time\": %.9g, \"generated\": %zu, \"removed\": "
                          "%zu, \"spray\": %zu, \"foam\": %zu, \"bubbles\": %zu, \"total\": %zu}\n",
                          fs::path(frames[f]).filename().string().c_str(), p.time, c.generated,
                          c.removed, c.spray, c.foam, c.bubbles, sim->particles().size());
            stats += line;
            writeAtomically((fs::path(outDir) / "whitewater.jsonl").string(), stats);
        }
        std::printf("sph_whitewater: %zu frames, %zu whitewater particles in the last, written "
                    "to %s\n", written, sim ? sim->particles().size() : std::size_t(0),
                    outDir.c_str());
        return 0;
    } catch (const sph::surfacing::SettingsError& e) {
        std::cerr << "sph_whitewater: " << e.what() << "\n";
        return 2;
    } catch (const sph::volume::IoError& e) {
        std::cerr << "sph_whitewater: " << e.what() << "\n";
        return 2;
    } catch (const ww::WhitewaterError& e) {
        std::cerr << "sph_whitewater: " << e.what() << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "sph_whitewater: " << e.what() << "\n";
        return 1;
    }
}
