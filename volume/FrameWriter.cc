/// @file FrameWriter.cc

#include "volume/FrameWriter.h"

#include "volume/Collision.h"
#include "volume/Points.h"
#include "volume/Rasterize.h"
#include "volume/Surface.h"
#include "volume/VdbFile.h"

#include <sph/Version.h>

namespace sph::volume {

namespace {

void describe(openvdb::MetaMap& m, const RasterSettings& s, const FrameMetadata& f,
              std::size_t particleCount, float surfaceOffset) {
    m.insertMeta("frame", openvdb::Int32Metadata(f.frame));
    m.insertMeta("time", openvdb::DoubleMetadata(f.time));
    m.insertMeta("fps", openvdb::DoubleMetadata(f.fps));
    m.insertMeta("sceneName", openvdb::StringMetadata(f.sceneName));
    m.insertMeta("voxelSize", openvdb::FloatMetadata(s.voxelSize));
    m.insertMeta("supportRadius", openvdb::FloatMetadata(s.supportRadius));
    m.insertMeta("particleMass", openvdb::FloatMetadata(s.particleMass));
    m.insertMeta("restDensity", openvdb::FloatMetadata(s.restDensity));
    m.insertMeta("particleSpacing", openvdb::FloatMetadata(s.particleSpacing));
    m.insertMeta("particleCount", openvdb::Int64Metadata(openvdb::Int64(particleCount)));
    m.insertMeta("isoValue", openvdb::FloatMetadata(f.isoValue));
    m.insertMeta("surfaceKernel", openvdb::StringMetadata(surfaceKernelName(s.kernel)));
    m.insertMeta("densityKernel", openvdb::StringMetadata(densityKernelName(s.densityKernel)));
    m.insertMeta("surfaceOffset", openvdb::FloatMetadata(surfaceOffset));
    m.insertMeta("lengthUnit", openvdb::StringMetadata("m"));
    m.insertMeta("timeUnit", openvdb::StringMetadata("s"));
    m.insertMeta(openvdb::GridBase::META_GRID_CREATOR, openvdb::StringMetadata(sph::kCreator));
}

} // namespace

struct CollisionGrid::Impl {
    openvdb::FloatGrid::Ptr grid; ///< null without solids
};

CollisionGrid::CollisionGrid(const std::vector<geometry::SolidPtr>& solids, float voxelSize,
                             float halfWidth) {
    initializeOpenVdb();
    auto impl = std::make_shared<Impl>();
    impl->grid = collisionLevelSet(solids, voxelSize, halfWidth);
    mImpl = std::move(impl);
}

std::uint64_t CollisionGrid::activeVoxels() const {
    return mImpl->grid ? mImpl->grid->activeVoxelCount() : 0;
}

struct SharedRaster::Impl {
    RasterGrids grids;
};

SharedRaster::SharedRaster(const ParticleView& view, const RasterSettings& settings,
                           bool withVelocity) {
    ParticleView particles = view;
    if (!withVelocity)
        particles.velocities = nullptr;
    auto impl = std::make_shared<Impl>();
    impl->grids = rasterize(particles, settings);
    mImpl = std::move(impl);
}

std::string SharedRaster::pack() const { return packLeaves(mImpl->grids); }

void SharedRaster::merge(const std::string& packed) { mergeLeaves(mImpl->grids, packed); }

FrameSummary writeFrame(const std::string& path, const ParticleView& view,
                        const RasterSettings& settings, const FrameMetadata& metadata,
                        const WriteOptions& options, const SharedRaster* rasterised) {
    if (options.surface)
        validateSurface(metadata.isoValue, options.surfaceHalfWidth, options.surfaceOffset);
    ParticleView particles = view;
    if (!options.velocity)
        particles.velocities = nullptr;
    RasterGrids grids;
    if (rasterised) {
        grids = rasterised->impl().grids;
        if (!options.velocity)
            grids.vel = nullptr;
    } else {
        grids = rasterize(particles, settings);
    }

    openvdb::MetaMap fileMeta;
    describe(fileMeta, settings, metadata, view.count, options.surfaceOffset);
    openvdb::GridCPtrVec out;
    grids.density->setSaveFloatAsHalf(options.half);
    describe(*grids.density, settings, metadata, view.count, options.surfaceOffset);
    out.push_back(grids.density);
    if (grids.vel) {
        grids.vel->setSaveFloatAsHalf(options.half);
        describe(*grids.vel, settings, metadata, view.count, options.surfaceOffset);
        out.push_back(grids.vel);
    }

    if (options.surface) {
        openvdb::FloatGrid::Ptr surface;
        if (grids.density->empty()) {
            surface = openvdb::createLevelSet<openvdb::FloatGrid>(settings.voxelSize,
                                                                  options.surfaceHalfWidth);
            surface->setName("surface");
        } else {
            surface =
                surfaceFromDensity(*grids.density, metadata.isoValue, options.surfaceHalfWidth,
                                   SurfaceMethod::Crossings, options.surfaceOffset);
        }
        surface->setSaveFloatAsHalf(options.half);
        describe(*surface, settings, metadata, view.count, options.surfaceOffset);
        out.push_back(surface);
    }

    FrameSummary summary;
    if (!options.pointsPath.empty()) {
        // Its own file, written before the frame: a frame on disk always has its points, and
        // the frame stays readable by tools that know no PointDataGrid (Debian's pyopenvdb).
        auto points =
            pointsFromParticles(view, options.pointsCellInSpacings * settings.particleSpacing);
        describe(*points, settings, metadata, view.count, options.surfaceOffset);
        openvdb::MetaMap pointsMeta;
        describe(pointsMeta, settings, metadata, view.count, options.surfaceOffset);
        summary.pointsFileBytes = writeVdbAtomically(options.pointsPath, {points}, pointsMeta);
        summary.hasPoints = true;
    }

    if (options.collision && options.collision->impl().grid) {
        // The tree and transform shared, the metadata copied: this frame's goes on the copy.
        openvdb::FloatGrid::Ptr collision =
            openvdb::gridPtrCast<openvdb::FloatGrid>(options.collision->impl().grid->copyGrid());
        collision->setSaveFloatAsHalf(options.half);
        describe(*collision, settings, metadata, view.count, options.surfaceOffset);
        out.push_back(collision);
        summary.hasCollision = true;
    }
    summary.activeVoxels = grids.density->activeVoxelCount();
    summary.hasVelocity = bool(grids.vel);
    summary.hasSurface = options.surface;
    summary.fileBytes = writeVdbAtomically(path, out, fileMeta);
    return summary;
}

} // namespace sph::volume
