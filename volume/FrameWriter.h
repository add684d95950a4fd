#pragma once
/// @file FrameWriter.h
/// One simulation frame -> one .vdb file, written atomically. No OpenVDB in this header:
/// tools call it with the plain structs of ParticleView.h.
///
/// File contents: a `density` grid (fog volume, rho / rho0); when the particles have
/// velocities and WriteOptions::velocity is set, a `vel` grid (m/s) (see Rasterize.h); when
/// WriteOptions::surface is set, a `surface` narrow-band level set of density = isoValue
/// (see Surface.h); when WriteOptions::collision is set, a `collision` narrow-band level set
/// of the obstacles (see Collision.h). When WriteOptions::pointsPath is set, a `points`
/// PointDataGrid with the particles' position, `v`, `density` and `id` (see Points.h) goes to
/// a file of its own there: a reader that knows no PointDataGrid (Debian's pyopenvdb) cannot
/// even list the grids of a file that holds one.
/// Compression: Blosc (zip when OpenVDB lacks Blosc), plus active-mask compression.
///
/// Metadata, on the file and on every grid (lowerCamel keys, OpenVDB's own `creator` key):
/// | key             | type   | meaning                                          |
/// |-----------------|--------|--------------------------------------------------|
/// | frame           | int32  | 1-based frame number (FrameMetadata::frame)      |
/// | time            | double | simulated time of the frame, s                   |
/// | fps             | double | frames per simulated second                      |
/// | sceneName       | string | scene name                                       |
/// | voxelSize       | float  | voxel edge, m                                    |
/// | supportRadius   | float  | SPH kernel support h, m                          |
/// | particleMass    | float  | particle mass m, kg                              |
/// | restDensity     | float  | rho0, kg/m^3 (density grid values are rho/rho0)  |
/// | particleSpacing | float  | initial particle spacing d, m                    |
/// | particleCount   | int64  | number of particles rasterised                   |
/// | isoValue        | float  | suggested iso value of `density` for meshing     |
/// | surfaceKernel   | string | "isotropic" or "anisotropic" (RasterSettings)    |
/// | densityKernel   | string | "poly6", "cubicSpline" or "wendlandC2": the      |
/// |                 |        | isotropic kernel (RasterSettings::densityKernel) |
/// | surfaceOffset   | float  | how far `surface` lies outside the density's iso |
/// |                 |        | surface, m (WriteOptions::surfaceOffset)         |
/// | lengthUnit      | string | "m"                                              |
/// | timeUnit        | string | "s"                                              |
/// | creator         | string | sph::kCreator, e.g. "sphvdb 0.1.0"               |

#include "volume/Errors.h"
#include "volume/ParticleView.h"

#include <geometry/SolidFwd.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace sph::volume {

/// The obstacles' `collision` level set, made once (Collision.h) and put into every frame
/// written with it: once for obstacles that stay still, once a frame for moving ones.
class CollisionGrid {
public:
    /// The union of @a solids, voxels of @a voxelSize (the density grid's), a band of
    /// @a halfWidth voxels each side. @throw RasterError for a bad size.
    CollisionGrid(const std::vector<geometry::SolidPtr>& solids, float voxelSize,
                  float halfWidth = 3.0f);
    /// Active voxels (0 without solids).
    std::uint64_t activeVoxels() const;

    struct Impl;
    const Impl& impl() const { return *mImpl; }

private:
    std::shared_ptr<const Impl> mImpl;
};

/// What goes into a frame file besides `density`.
struct WriteOptions {
    bool half = false;             ///< store float grids as 16-bit halves (smaller, ~3 digits)
    bool velocity = true;          ///< write `vel` when the particles have velocities
    bool surface = true;           ///< write `surface`, the level set of density = isoValue
    float surfaceHalfWidth = 3.0f; ///< narrow-band half width of `surface`, voxels (>= 1)
    /// `surface` is the density's iso surface moved outwards by this, m: 0 for the
    /// isotropic kernel, flatSurfaceShift() (Surface.h) for the anisotropic one, so that it
    /// keeps the fluid's volume. Meshers of `density` read it from the metadata.
    float surfaceOffset = 0.0f;
    /// Where to write `points`, the particles as a PointDataGrid, in a file of its own
    /// (atomically, before the frame); empty: no points.
    std::string pointsPath;
    /// Voxel size of `points` in particle spacings (about 8 points a voxel at 2).
    float pointsCellInSpacings = 2.0f;
    /// The obstacles' `collision` level set to write; none when null or empty.
    std::shared_ptr<const CollisionGrid> collision;
};

/// What was written.
struct FrameSummary {
    std::uint64_t activeVoxels = 0; ///< active voxels of `density`
    std::uint64_t fileBytes = 0;    ///< size of the file written
    std::uint64_t pointsFileBytes = 0; ///< size of the points file (0 without)
    bool hasVelocity = false;       ///< a `vel` grid was written
    bool hasSurface = false;        ///< a `surface` grid was written
    bool hasPoints = false;         ///< a points file was written
    bool hasCollision = false;      ///< a `collision` grid was written
};

/// Rasterises `view` and writes the grids to `path` (conventionally `<prefix>_NNNN.vdb`):
/// first to `<path>.tmp.<pid>` in the same directory, then renamed over `path`; the points
/// file, if any, the same way before it (its folder must exist).
/// @throw RasterError for bad particles or settings (nothing is written).
/// @throw IoError naming `path` and the reason when the file cannot be written; the
///        temporary is removed and an existing file at `path` is left as it was.
/// With @a rasterised (the shares of every process, merged), its grids are written instead of
/// rasterising `view` again.
FrameSummary writeFrame(const std::string& path, const ParticleView& view,
                        const RasterSettings& settings, const FrameMetadata& metadata,
                        const WriteOptions& options = {},
                        const class SharedRaster* rasterised = nullptr);

/// A frame's `density` and `vel` grids rasterised in shares by several processes (sph_sim
/// under mpirun), OpenVDB kept inside: each process rasterises the leaves of its slab of the
/// share axis (settings.shareAxis, shareFrom, shareTo) from the frame's particles within
/// shareReach() of it, in the whole frame's order (its own and a halo), sends pack() to
/// the first, which merge()s them all and passes the result to writeFrame(). The merged grids
/// are those of one process alone.
class SharedRaster {
public:
    /// This process's share (@a withVelocity: the `vel` grid too).
    /// @throw RasterError for bad particles or settings.
    SharedRaster(const ParticleView& view, const RasterSettings& settings, bool withVelocity);
    std::string pack() const;
    /// @throw RasterError for bytes that are not another share of such grids.
    void merge(const std::string& packed);

    struct Impl;
    const Impl& impl() const { return *mImpl; }

private:
    std::shared_ptr<Impl> mImpl;
};

} // namespace sph::volume
