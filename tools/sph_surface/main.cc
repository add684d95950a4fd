// sph_surface: frame files (.vdb) -> one mesh file per frame. See docs/surfacing.md.
#include <surfacing/Errors.h>
#include <surfacing/FrameNames.h>
#include <surfacing/MeshIO.h>
#include <surfacing/Surfacer.h>
#include <surfacing/VdbIO.h>

#include <cluster/Processes.h>
#include <sph/Version.h>
#include <volume/Errors.h>
#include <volume/Points.h>
#include <volume/Rasterize.h>

#include <CLI/CLI.hpp>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <unistd.h>

namespace surf = sph::surfacing;

namespace {

struct Options {
    std::vector<std::string> frames;
    std::string outDir;
    std::string gridName = "density";
    std::optional<float> iso;
    std::string mesher = "mc";
    std::string format = "ply";
    int threads = 0;
    double adaptivity = 0.0;
    int smooth = 0;
    float smoothLambda = 0.5f;
    float smoothMu = -0.53f;
    std::string frameRange;
    bool compare = false;
    std::string kernel = "frame";
    sph::volume::AnisotropySettings anisotropy;
    bool noSurfaceOffset = false;
};

/// flatSurfaceShift() once for each set of a frame's constants (the anisotropy settings are
/// the run's, --anisotropy-*): the frames of one run share them, and each shift rasterises 16
/// lattices twice (0.2 s at the defaults).
float cachedShift(const sph::volume::RasterSettings& s, float iso) {
    static std::mutex mutex;
    static std::map<std::array<float, 7>, float> shifts;
    const std::array<float, 7> key{s.voxelSize,
                                   s.supportRadius,
                                   s.particleMass,
                                   s.restDensity,
                                   s.particleSpacing,
                                   iso,
                                   float(static_cast<int>(s.densityKernel))};
    std::lock_guard<std::mutex> lock(mutex);
    const auto it = shifts.find(key);
    return it != shifts.end() ? it->second
                              : shifts.emplace(key, sph::volume::flatSurfaceShift(s, iso)).first->second;
}

/// --kernel anisotropic: the frame's density again, from its points file, with the
/// anisotropic kernel and the frame's own voxel size, support, mass and rest density.
openvdb::FloatGrid::Ptr anisotropicGrid(const std::string& frame,
                                        const sph::volume::AnisotropySettings& anisotropy,
                                        float iso) {
    const openvdb::FloatGrid::Ptr density = surf::readFloatGrid(frame, "density");
    sph::volume::RasterSettings s;
    try {
        s.voxelSize = density->metaValue<float>("voxelSize");
        s.supportRadius = density->metaValue<float>("supportRadius");
        s.particleMass = density->metaValue<float>("particleMass");
        s.restDensity = density->metaValue<float>("restDensity");
        s.particleSpacing = density->metaValue<float>("particleSpacing");
        // The isotropic kernel the flat-surface shift is measured against: the run's
        // (frames written before sph_sim named it used poly6).
        if (const auto named = density->getMetadata<openvdb::StringMetadata>("densityKernel"))
            if (!sph::volume::densityKernelNamed(named->value(), s.densityKernel))
                throw surf::FrameReadError(frame, "its density grid's densityKernel \"" +
                                                      named->value() +
                                                      "\" is none of poly6, cubicSpline, "
                                                      "wendlandC2");
    } catch (const openvdb::Exception& e) {
        throw surf::FrameReadError(frame, std::string("--kernel anisotropic needs the metadata "
                                                      "of a frame of sph_sim: ") + e.what());
    }
    s.pruneBelow = 1e-3f; // sph_sim's default --prune
    s.kernel = sph::volume::SurfaceKernel::Anisotropic;
    s.anisotropy = anisotropy;
    const std::string points = sph::surfacing::pointsPathFor(frame);
    if (!std::filesystem::exists(points))
        throw surf::FrameReadError(frame, "--kernel anisotropic needs the frame's particles, "
                                          "and " + points + " does not exist (was the run made "
                                          "with --no-points?)");
    try {
        const sph::volume::PointsFile particles = sph::volume::readPointsFile(points);
        openvdb::FloatGrid::Ptr grid = sph::volume::rasterizeDensity(particles.view(), s);
        sph::surfacing::copyMissingMetadata(*density, *grid);
        grid->insertMeta("surfaceKernel", openvdb::StringMetadata("anisotropic"));
        // Meshed as sph_sim's anisotropic `surface`: moved out by the flat-surface shift.
        grid->insertMeta("surfaceOffset",
                         openvdb::FloatMetadata(cachedShift(s, iso)));
        return grid;
    } catch (const sph::volume::IoError& e) {
        throw surf::FrameReadError("", e.what());
    } catch (const sph::volume::RasterError& e) {
        throw surf::FrameReadError(points, e.what());
    }
}

/// One frame's outcome.
struct FrameOutcome {
    bool ok = false;
    std::string error;
    surf::MeshSummary mesh;
    std::optional<surf::Comparison> comparison;
};

/// Redraws a one-line bar on stderr when it is a terminal; silent otherwise.
class Progress {
public:
    Progress(std::size_t total, bool allowed)
        : mTotal(total), mEnabled(allowed && ::isatty(STDERR_FILENO) != 0) {
        draw();
    }
    void advance() {
        std::lock_guard<std::mutex> lock(mMutex);
        ++mDone;
        draw();
    }
    void finish() {
        std::lock_guard<std::mutex> lock(mMutex);
        if (mEnabled)
            std::fputs("\r\033[K", stderr);
    }
    /// Print a line above the bar.
    void message(const std::string& line) {
        std::lock_guard<std::mutex> lock(mMutex);
        if (mEnabled)
            std::fputs("\r\033[K", stderr);
        std::fprintf(stderr, "%s\n", line.c_str());
        draw();
    }

private:
    void draw() {
        if (!mEnabled)
            return;
        const int width = 40;
        const int filled = mTotal ? int(width * mDone / mTotal) : width;
        std::string bar(std::size_t(filled), '#');
        bar.resize(width, '.');
        std::fprintf(stderr, "\r[%s] %zu/%zu frames", bar.c_str(), mDone, mTotal);
        std::fflush(stderr);
    }

    std::size_t mTotal, mDone = 0;
    bool mEnabled;
    std::mutex mMutex;
};

FrameOutcome processFrame(const std::string& frame, const std::string& meshPath,
                          const surf::SurfaceSettings& settings, bool compare) {
    FrameOutcome out;
    try {
        if (!compare) {
            out.mesh = surf::surfaceFrame(frame, meshPath, settings);
        } else {
            const auto [grid, iso] = surf::frameGrid(frame, settings);
            surf::TriangleMesh mc, vdb;
            try {
                out.comparison = surf::compareMeshers(*grid, iso, settings.adaptivity, &mc, &vdb);
            } catch (const surf::SettingsError& e) {
                throw surf::SettingsError(frame, e.what());
            }
            const bool ours = settings.mesher == surf::Mesher::MarchingCubes;
            surf::smoothMesh(ours ? mc : vdb, settings, *grid); // the table compares raw meshes
            surf::writeMesh(ours ? mc : vdb, meshPath, settings.format);
            out.mesh = ours ? out.comparison->mc : out.comparison->vdb;
        }
        out.ok = true;
    } catch (const surf::Error& e) {
        out.error = e.what();
    } catch (const std::exception& e) {
        out.error = frame + ": " + e.what();
    }
    return out;
}

/// The --compare table, from the entries of compare.json (each process's frames, gathered).
void printComparison(const nlohmann::json& entries) {
    std::printf("%-24s %9s %9s %8s %10s %10s %3s | %9s %8s %10s %10s %3s | %9s %9s\n", "frame",
                "voxels", "mc tris", "mc s", "mc volume", "mc area", "wt", "vdb tris", "vdb s",
                "vdb volume", "vdb area", "wt", "mean dist", "max dist");
    for (const nlohmann::json& c : entries) {
        const std::string name =
            std::filesystem::path(c["frame"].get<std::string>()).filename().string();
        const nlohmann::json &mc = c["mc"], &vdb = c["vdb"];
        std::printf("%-24s %9zu %9zu %8.4f %10.5g %10.5g %3s | %9zu %8.4f %10.5g %10.5g %3s | "
                    "%9.3g %9.3g\n",
                    name.c_str(), c["activeVoxels"].get<std::size_t>(),
                    mc["triangles"].get<std::size_t>(), mc["seconds"].get<double>(),
                    mc["volume"].get<double>(), mc["area"].get<double>(),
                    mc["watertight"].get<bool>() ? "yes" : "no",
                    vdb["triangles"].get<std::size_t>(), vdb["seconds"].get<double>(),
                    vdb["volume"].get<double>(), vdb["area"].get<double>(),
                    vdb["watertight"].get<bool>() ? "yes" : "no",
                    c["distance"]["mean"].get<double>(), c["distance"]["max"].get<double>());
    }
}

/// Writes the comparison document atomically to DIR/compare.json; false (said) on failure.
bool writeComparison(const nlohmann::json& doc, const std::string& outDir) {
    std::error_code ec;
    const std::filesystem::path jsonPath = std::filesystem::path(outDir) / "compare.json";
    const std::filesystem::path tmp = jsonPath.string() + ".tmp" + std::to_string(::getpid());
    {
        std::ofstream f(tmp);
        f << doc.dump(2) << "\n";
        if (!f) {
            std::cerr << tmp.string() << ": cannot write the comparison\n";
            std::filesystem::remove(tmp, ec);
            return false;
        }
    }
    std::filesystem::rename(tmp, jsonPath, ec);
    if (ec) {
        std::cerr << jsonPath.string() << ": cannot write the comparison: " << ec.message()
                  << "\n";
        std::filesystem::remove(tmp, ec);
        return false;
    }
    std::printf("comparison written to %s\n", jsonPath.string().c_str());
    return true;
}

/// Sets @a sharing once the frames are shared out among the processes.
int run(const Options& opt, const sph::cluster::Processes& processes, bool& sharing) {
    surf::SurfaceSettings settings;
    settings.gridName = opt.gridName;
    settings.isoValue = opt.iso;
    settings.mesher = surf::parseMesher(opt.mesher);
    settings.format = surf::parseMeshFormat(opt.format);
    settings.adaptivity = opt.adaptivity;
    settings.smoothing.iterations = opt.smooth;
    settings.smoothing.lambda = opt.smoothLambda;
    settings.smoothing.mu = opt.smoothMu;
    if (opt.kernel == "anisotropic")
        settings.gridSource = [a = opt.anisotropy, iso = opt.iso.value_or(0.5f)](
                                  const std::string& frame) { return anisotropicGrid(frame, a, iso); };
    settings.applySurfaceOffset = !opt.noSurfaceOffset;
    if (opt.smooth > 0) {
        try { // once here, not per frame
            surf::checkSmoothing(settings.smoothing);
        } catch (const surf::SettingsError& e) {
            throw surf::SettingsError("", std::string("--smooth: ") + e.what());
        }
    }
    if (!(opt.adaptivity >= 0.0 && opt.adaptivity <= 1.0)) {
        throw surf::SettingsError("", "--adaptivity must lie in [0, 1]");
    }
    std::optional<surf::FrameRange> range;
    if (!opt.frameRange.empty())
        range = surf::parseFrameRange(opt.frameRange);

    // Under mpirun, the processes on one machine share its cores unless --threads says.
    const int threadCount = opt.threads > 0 ? opt.threads : processes.defaultThreads();
    std::unique_ptr<tbb::global_control> threads;
    if (threadCount > 0) {
        threads = std::make_unique<tbb::global_control>(
            tbb::global_control::max_allowed_parallelism, std::size_t(threadCount));
    }

    const std::vector<std::string> frames = surf::expandFrameArguments(opt.frames);
    const std::vector<std::size_t> selected = surf::selectFrames(frames, range);
    if (selected.empty()) {
        std::cerr << "sph_surface: --frames " << opt.frameRange << ": no frame in range\n";
        return 1;
    }
    std::error_code ec;
    std::filesystem::create_directories(opt.outDir, ec);
    if (!std::filesystem::is_directory(opt.outDir)) {
        std::cerr << opt.outDir << ": cannot create the output directory"
                  << (ec ? ": " + ec.message() : "") << "\n";
        return 1;
    }

    // Two frames with the same stem would overwrite each other's mesh.
    std::vector<std::string> meshPaths;
    std::map<std::string, std::string> owner;
    for (std::size_t i : selected) {
        meshPaths.push_back(surf::meshPathFor(frames[i], opt.outDir, settings.format));
        const auto [it, fresh] = owner.emplace(meshPaths.back(), frames[i]);
        if (!fresh) {
            std::cerr << frames[i] << ": same mesh name " << meshPaths.back() << " as "
                      << it->second << "\n";
            return 1;
        }
    }

    // Under mpirun each process meshes every size-th frame of the selection from its rank on.
    std::vector<std::size_t> mine;
    for (std::size_t n = std::size_t(processes.rank()); n < selected.size();
         n += std::size_t(processes.size()))
        mine.push_back(n);

    sharing = true;
    const auto start = std::chrono::steady_clock::now();
    std::vector<FrameOutcome> outcomes(mine.size());
    Progress progress(processes.distributed() ? 0 : mine.size(), !processes.distributed());
    // Frames are independent: one task each (each mesher is itself parallel).
    tbb::parallel_for(std::size_t(0), mine.size(), [&](std::size_t k) {
        const std::size_t n = mine[k];
        outcomes[k] = processFrame(frames[selected[n]], meshPaths[n], settings, opt.compare);
        if (!outcomes[k].ok)
            progress.message(outcomes[k].error);
        progress.advance();
    });
    progress.finish();

    std::uint64_t failed = 0, triangles = 0;
    nlohmann::json comparisons = nlohmann::json::array();
    for (std::size_t k = 0; k < mine.size(); ++k) {
        const FrameOutcome& o = outcomes[k];
        if (!o.ok)
            ++failed;
        triangles += o.mesh.triangles;
        if (o.comparison) {
            nlohmann::json entry = surf::toJson(*o.comparison);
            entry["frame"] = frames[selected[mine[k]]];
            entry["selection"] = mine[k];
            comparisons.push_back(entry);
        }
    }
    failed = processes.sum(failed);
    triangles = processes.sum(triangles);
    const std::vector<std::string> parts = processes.gather(comparisons.dump());
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!processes.first())
        return failed ? 2 : 0;

    if (opt.compare) {
        // In the selection's order, whichever process meshed each frame.
        std::vector<nlohmann::json> entries;
        for (const std::string& part : parts)
            for (nlohmann::json& entry : nlohmann::json::parse(part))
                entries.push_back(std::move(entry));
        std::sort(entries.begin(), entries.end(), [](const nlohmann::json& a,
                                                     const nlohmann::json& b) {
            return a["selection"].get<std::size_t>() < b["selection"].get<std::size_t>();
        });
        nlohmann::json doc = nlohmann::json::array();
        for (nlohmann::json& entry : entries) {
            entry.erase("selection");
            doc.push_back(std::move(entry));
        }
        printComparison(doc);
        if (!writeComparison(doc, opt.outDir))
            return 1;
    }

    std::printf("sph_surface: %zu frames (%llu failed), %llu triangles, %.2f s, mesher %s, %s%s\n",
                selected.size(), static_cast<unsigned long long>(failed),
                static_cast<unsigned long long>(triangles), seconds, opt.mesher.c_str(),
                opt.format.c_str(),
                processes.distributed()
                    ? (", " + std::to_string(processes.size()) + " processes").c_str()
                    : "");
    return failed ? 2 : 0;
}

} // namespace

int main(int argc, char** argv) {
    Options opt;
    CLI::App app{"sph_surface: mesh the density grid of each frame file (.vdb), one mesh file "
                 "per frame, named after it (frames/dam_0007.vdb -> DIR/dam_0007.ply)."};
    app.set_version_flag("--version", std::string("sph_surface ") + sph::kVersion);
    app.add_option("FRAMES", opt.frames,
                   "frame files (.vdb), folders of them, or patterns: frames/dam_{}.vdb (any "
                   "number) or frames/dam_%04d.vdb (four digits), ordered by the number")
        ->required();
    app.add_option("-o,--output", opt.outDir, "output directory (created if missing)")->required();
    app.add_option("--grid", opt.gridName, "name of the float grid to mesh")->capture_default_str();
    app.add_option("--iso", opt.iso,
                   "iso value (default: 0.5 for a fog density rho/rho0, 0 for a level set)");
    app.add_option("--mesher", opt.mesher,
                   "mc: our marching cubes; vdb: openvdb::tools::volumeToMesh")
        ->check(CLI::IsMember({"mc", "vdb"}))
        ->capture_default_str();
    app.add_option("--format", opt.format, "ply: binary PLY; obj: Wavefront OBJ (text)")
        ->check(CLI::IsMember({"ply", "obj"}))
        ->capture_default_str();
    app.add_option("--threads", opt.threads, "worker threads (0: all cores)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    app.add_option("--adaptivity", opt.adaptivity, "volumeToMesh adaptivity in [0, 1]")
        ->check(CLI::Range(0.0, 1.0))
        ->capture_default_str();
    app.add_option("--frames", opt.frameRange,
                   "only frames A-B (or A): numbers from the last digits of each file name; "
                   "a name without digits counts as its position in the list (from 0)");
    app.add_option("--smooth", opt.smooth,
                   "Taubin lambda/mu smoothing of each mesh: this many pairs of steps (0: off); "
                   "keeps the volume, no vertex moves more than a voxel")
        ->check(CLI::Range(0, 1000))
        ->capture_default_str();
    app.add_option("--smooth-lambda", opt.smoothLambda, "the shrinking step, in (0, 1)")
        ->capture_default_str();
    app.add_option("--smooth-mu", opt.smoothMu, "the inflating step, below -lambda")
        ->capture_default_str();
    app.add_option("--kernel", opt.kernel,
                   "frame: mesh the frame's grid as it is; anisotropic: rasterise the frame's "
                   "density again from its particles (DIR/points/, as sph_sim writes them) with "
                   "anisotropic kernels (Yu and Turk 2013, docs/surfacing.md)")
        ->check(CLI::IsMember({"frame", "anisotropic"}))
        ->capture_default_str();
    app.add_option("--anisotropy-radius", opt.anisotropy.radiusFactor,
                   "--kernel anisotropic: neighbourhood radius, in kernel supports")
        ->check(CLI::Range(0.01f, 4.0f))
        ->capture_default_str();
    app.add_option("--anisotropy-smoothing", opt.anisotropy.smoothing,
                   "--kernel anisotropic: how far each kernel centre moves to its neighbourhood's "
                   "mean (0 to 1; smoother, but the water shrinks)")
        ->check(CLI::Range(0.0f, 1.0f))
        ->capture_default_str();
    app.add_option("--anisotropy-inflation", opt.anisotropy.inflation,
                   "--kernel anisotropic: Taubin's inflating step on the centres (-1 to 0)")
        ->check(CLI::Range(-1.0f, 0.0f))
        ->capture_default_str();
    app.add_flag("--no-surface-offset", opt.noSurfaceOffset,
                 "mesh an anisotropic density's own iso surface, not the one moved out by its "
                 "surfaceOffset (the flat-surface shift that gives the fluid back its volume)");
    app.add_option("--anisotropy-stretch", opt.anisotropy.maxStretch,
                   "--kernel anisotropic: largest ratio of a kernel's longest to shortest axis")
        ->check(CLI::Range(1.0f, 100.0f))
        ->capture_default_str();
    app.add_flag("--compare", opt.compare,
                 "run both meshers on every frame; print a table and write DIR/compare.json "
                 "(the mesh written is still the --mesher one)");
    std::optional<sph::cluster::Processes> processes;
    try {
        processes.emplace(argc, argv);
    } catch (const std::exception& e) {
        std::cerr << "sph_surface: " << e.what() << "\n";
        return 1;
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        // Every process parses the same arguments: the first one speaks for all.
        if (processes->first())
            return app.exit(e);
        return e.get_exit_code();
    }

    // Until the frames are shared out every process meets the same errors (the same arguments,
    // the same files): the first one reports them. After that a failure is one process's own,
    // and stops them all (none may wait for it in a collective call).
    bool sharing = false;
    try {
        return run(opt, *processes, sharing);
    } catch (const std::exception& e) {
        if (processes->first() || sharing)
            std::cerr << "sph_surface: " << e.what() << "\n";
        if (sharing)
            processes->abort(1);
        return 1;
    }
}
