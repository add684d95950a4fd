#include "Surfacer.h"

#include "Errors.h"
#include "MarchingCubes.h"
#include "VdbIO.h"
#include "VdbMesher.h"

#include "volume/Errors.h"
#include "volume/Surface.h"

#include <chrono>

namespace sph::surfacing {

namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

nlohmann::json toJson(const MeshSummary& s) {
    return {{"vertices", s.vertices},
            {"triangles", s.triangles},
            {"seconds", s.seconds},
            {"volume", s.volume},
            {"area", s.area},
            {"watertight", s.edges.watertight()},
            {"boundaryEdges", s.edges.boundaryEdges},
            {"nonManifoldEdges", s.edges.nonManifoldEdges},
            {"misorientedEdges", s.edges.misorientedEdges},
            {"degenerateTriangles", s.edges.degenerateTriangles}};
}

} // namespace

Mesher parseMesher(const std::string& name) {
    if (name == "mc")
        return Mesher::MarchingCubes;
    if (name == "vdb")
        return Mesher::Vdb;
    throw SettingsError("", "unknown mesher '" + name + "' (expected mc or vdb)");
}

std::string mesherName(Mesher mesher) {
    return mesher == Mesher::MarchingCubes ? "mc" : "vdb";
}

float defaultIsoValue(const openvdb::FloatGrid& grid) {
    return grid.getGridClass() == openvdb::GRID_LEVEL_SET ? 0.0f : 0.5f;
}

TriangleMesh meshGrid(const openvdb::FloatGrid& grid, Mesher mesher, float isoValue,
                      double adaptivity) {
    if (mesher == Mesher::MarchingCubes) {
        return marchingCubes(grid, settingsFor(grid, isoValue));
    }
    if (!(adaptivity >= 0.0 && adaptivity <= 1.0)) {
        throw SettingsError("", "adaptivity " + std::to_string(adaptivity) + " is outside [0, 1]");
    }
    return vdbVolumeToMesh(grid, isoValue, adaptivity);
}

MeshSummary summarize(const TriangleMesh& mesh, double seconds) {
    MeshSummary s;
    s.vertices = mesh.points.size();
    s.triangles = mesh.triangles.size();
    s.seconds = seconds;
    s.volume = enclosedVolume(mesh);
    s.area = surfaceArea(mesh);
    s.edges = edgeReport(mesh);
    return s;
}

void smoothMesh(TriangleMesh& mesh, const SurfaceSettings& settings,
                const openvdb::FloatGrid& grid) {
    if (settings.smoothing.iterations == 0)
        return;
    SmoothingSettings smoothing = settings.smoothing;
    smoothing.maxDisplacement = static_cast<float>(grid.voxelSize()[0]);
    taubinSmooth(mesh, smoothing);
}

FrameGrid frameGrid(const std::string& framePath, const SurfaceSettings& settings) {
    FrameGrid out;
    out.grid = settings.gridSource ? settings.gridSource(framePath)
                                   : readFloatGrid(framePath, settings.gridName);
    out.isoValue = settings.isoValue.value_or(defaultIsoValue(*out.grid));
    const auto offset = out.grid->getMetadata<openvdb::FloatMetadata>("surfaceOffset");
    if (!settings.applySurfaceOffset || out.grid->getGridClass() == openvdb::GRID_LEVEL_SET ||
        !offset || offset->value() == 0.0f)
        return out;
    try {
        openvdb::FloatGrid::Ptr surface = volume::surfaceFromDensity(
            *out.grid, out.isoValue, 3.0f, volume::SurfaceMethod::Crossings, offset->value());
        copyMissingMetadata(*out.grid, *surface);
        out.grid = std::move(surface);
    } catch (const volume::RasterError& e) {
        throw SettingsError(framePath, std::string("surfaceOffset: ") + e.what());
    }
    out.isoValue = 0.0f;
    return out;
}

MeshSummary surfaceFrame(const std::string& framePath, const std::string& meshPath,
                         const SurfaceSettings& settings) {
    const auto [grid, iso] = frameGrid(framePath, settings);
    const auto start = std::chrono::steady_clock::now();
    TriangleMesh mesh;
    try {
        mesh = meshGrid(*grid, settings.mesher, iso, settings.adaptivity);
        smoothMesh(mesh, settings, *grid);
    } catch (const SettingsError& e) {
        throw SettingsError(framePath, e.what());
    }
    const double seconds = secondsSince(start);
    writeMesh(mesh, meshPath, settings.format);
    MeshSummary s;
    s.vertices = mesh.points.size();
    s.triangles = mesh.triangles.size();
    s.seconds = seconds;
    return s;
}

Comparison compareMeshers(const openvdb::FloatGrid& grid, float isoValue, double adaptivity,
                          TriangleMesh* mcMesh, TriangleMesh* vdbMesh) {
    Comparison c;
    c.isoValue = isoValue;
    c.adaptivity = adaptivity;
    c.activeVoxels = grid.tree().activeVoxelCount();
    c.voxelSize = grid.voxelSize()[0];

    auto start = std::chrono::steady_clock::now();
    TriangleMesh ours = meshGrid(grid, Mesher::MarchingCubes, isoValue, adaptivity);
    c.mc = summarize(ours, secondsSince(start));

    start = std::chrono::steady_clock::now();
    TriangleMesh theirs = meshGrid(grid, Mesher::Vdb, isoValue, adaptivity);
    c.vdb = summarize(theirs, secondsSince(start));

    c.distance = surfaceDistance(ours, theirs, c.voxelSize);
    if (mcMesh)
        *mcMesh = std::move(ours);
    if (vdbMesh)
        *vdbMesh = std::move(theirs);
    return c;
}

nlohmann::json toJson(const Comparison& c) {
    return {{"isoValue", c.isoValue},
            {"adaptivity", c.adaptivity},
            {"activeVoxels", c.activeVoxels},
            {"voxelSize", c.voxelSize},
            {"mc", toJson(c.mc)},
            {"vdb", toJson(c.vdb)},
            {"distance", {{"mean", c.distance.mean}, {"max", c.distance.max}}}};
}

} // namespace sph::surfacing
