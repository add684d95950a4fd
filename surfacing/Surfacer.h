#pragma once
/// @file Surfacer.h
/// One frame file -> one mesh file with either mesher, and the two meshers compared.

#include "MeshIO.h"
#include "MeshStats.h"
#include "Smoothing.h"
#include "TriangleMesh.h"

#include <nlohmann/json.hpp>
#include <openvdb/openvdb.h>

#include <functional>
#include <optional>
#include <string>

namespace sph::surfacing {

/// Which mesher: ours ("mc") or openvdb::tools::volumeToMesh ("vdb").
enum class Mesher { MarchingCubes, Vdb };

/// "mc" or "vdb". @throw SettingsError otherwise.
Mesher parseMesher(const std::string& name);
/// "mc" or "vdb".
std::string mesherName(Mesher mesher);

/// Default iso value for a grid: 0.5 for a fog density rho/rho0 (docs/surfacing.md), 0 for a
/// level set.
float defaultIsoValue(const openvdb::FloatGrid& grid);

/// Mesh @a grid with @a mesher; adaptivity applies to volumeToMesh only.
TriangleMesh meshGrid(const openvdb::FloatGrid& grid, Mesher mesher, float isoValue,
                      double adaptivity);

/// How a frame is surfaced.
struct SurfaceSettings {
    std::string gridName = "density";
    std::optional<float> isoValue; ///< unset: defaultIsoValue() of the grid
    Mesher mesher = Mesher::MarchingCubes;
    MeshFormat format = MeshFormat::Ply;
    double adaptivity = 0.0;
    /// Taubin smoothing after meshing (off: 0 iterations); its maxDisplacement is replaced
    /// by the grid's voxel size.
    SmoothingSettings smoothing;
    /// Where a frame's grid comes from (a tool that re-rasterises the frame's particles);
    /// unset: readFloatGrid(frame, gridName). It throws an Error naming the file.
    std::function<openvdb::FloatGrid::Ptr(const std::string& framePath)> gridSource;
    /// A fog density whose `surfaceOffset` metadata is not 0 (an anisotropic frame,
    /// FrameWriter.h) is meshed as its iso surface moved outwards by that offset (through
    /// its level set, volume::surfaceFromDensity), as sph_sim's `surface` grid is, so that
    /// the mesh keeps the fluid's volume. false: the density's own iso surface.
    bool applySurfaceOffset = true;
};

/// A grid to mesh and the iso value to mesh it at.
struct FrameGrid {
    openvdb::FloatGrid::Ptr grid;
    float isoValue = 0.0f;
};

/// The grid of @a framePath as @a settings say (gridSource, or the named grid of the file;
/// the offset level set for an offset density, see applySurfaceOffset) and its iso value
/// (settings.isoValue or defaultIsoValue(); 0 for the offset level set, which is made at
/// the density's iso value).
/// @throw FrameReadError, SettingsError naming the file.
FrameGrid frameGrid(const std::string& framePath, const SurfaceSettings& settings);

/// Smooths @a mesh as @a settings say (nothing with 0 iterations), no vertex moving more
/// than a voxel of @a grid, the grid it was meshed from.
void smoothMesh(TriangleMesh& mesh, const SurfaceSettings& settings,
                const openvdb::FloatGrid& grid);

/// What one mesher made of one grid.
struct MeshSummary {
    std::size_t vertices = 0;
    std::size_t triangles = 0;
    double seconds = 0.0; ///< meshing only (not reading or writing)
    double volume = 0.0;
    double area = 0.0;
    EdgeReport edges;
};

/// Measure @a mesh (made in @a seconds).
MeshSummary summarize(const TriangleMesh& mesh, double seconds);

/// Read the frame, mesh it, write the mesh atomically to @a meshPath.
/// @throw FrameReadError, MeshWriteError, SettingsError naming the file.
MeshSummary surfaceFrame(const std::string& framePath, const std::string& meshPath,
                         const SurfaceSettings& settings);

/// Both meshers on one grid.
struct Comparison {
    float isoValue = 0.0f;
    double adaptivity = 0.0;
    std::size_t activeVoxels = 0;
    double voxelSize = 0.0;
    MeshSummary mc;
    MeshSummary vdb;
    SurfaceDistance distance; ///< between the two surfaces, world units
};

/// Mesh @a grid with both meshers and measure both. Also returns our mesh in @a mcMesh and
/// volumeToMesh's in @a vdbMesh when given.
Comparison compareMeshers(const openvdb::FloatGrid& grid, float isoValue, double adaptivity,
                          TriangleMesh* mcMesh = nullptr, TriangleMesh* vdbMesh = nullptr);

/// JSON form of a comparison (what `--compare` writes).
nlohmann::json toJson(const Comparison& comparison);

} // namespace sph::surfacing
