// Hostile frame files: truncated, zeroed and bit-flipped copies of a real frame (written by
// sph::volume::writeFrame as sph_sim does) read and meshed in-process, and a sequence with
// broken frames through sph_surface. Every copy reads as a grid or fails with a FrameReadError
// naming the file; sph_surface writes the good frames' meshes and nothing for the bad ones.
#include "FrameCorruption.h"

#include <Commands.h>
#include <Files.h>

#include <surfacing/Errors.h>
#include <surfacing/MarchingCubes.h>
#include <surfacing/Surfacer.h>
#include <surfacing/VdbIO.h>

#include <assimp/Importer.hpp>
#include <assimp/scene.h>

#include <gtest/gtest.h>

#include <cmath>

#ifndef SPH_SURFACE_EXE
#error "SPH_SURFACE_EXE must name the sph_surface executable"
#endif

using namespace sph::surfacing;
using sph::test::scratchDir;
namespace fs = std::filesystem;

namespace {

/// "ok" when the frame reads and meshes into a valid mesh, else the error message.
std::string readAndMesh(const std::string& path) {
    try {
        const auto grid = readFloatGrid(path, "density");
        const TriangleMesh mesh = marchingCubes(*grid, settingsFor(*grid, defaultIsoValue(*grid)));
        for (const Vec3f& p : mesh.points)
            if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
                return "BAD: non-finite vertex";
        for (const Triangle& t : mesh.triangles)
            for (std::uint32_t v : t)
                if (v >= mesh.points.size())
                    return "BAD: index out of range";
        return "ok";
    } catch (const FrameReadError& e) {
        if (e.file() != path || std::string(e.what()).rfind(path + ": ", 0) != 0)
            return std::string("BAD: does not name the file: ") + e.what();
        return e.what();
    } catch (const SettingsError& e) {
        return e.what();
    } catch (const std::exception& e) {
        return std::string("BAD: not a FrameReadError: ") + e.what();
    }
}

} // namespace

TEST(CorruptFrames, EveryCopyReadsOrFailsWithAFrameReadErrorNamingTheFile) {
    const fs::path dir = scratchDir("corrupt_lib");
    const std::string original = (dir / "real_0001.vdb").string();
    sph::test::writeRealFrame(original);
    ASSERT_EQ("ok", readAndMesh(original));
    const auto copies = sph::test::corruptCopies(sph::test::readBytes(original), 24, 120);
    int failed = 0;
    for (const auto& c : copies) {
        const std::string path = (dir / (c.name + ".vdb")).string();
        sph::test::writeBytes(path, c.bytes);
        const std::string outcome = readAndMesh(path);
        EXPECT_EQ(std::string::npos, outcome.find("BAD")) << c.name << ": " << outcome;
        if (c.truncated) {
            EXPECT_NE("ok", outcome) << c.name << " is truncated but read as a grid";
        }
        failed += outcome != "ok";
        fs::remove(path);
    }
    // Most bit flips land in voxel data and some still read: check that the test corrupts.
    EXPECT_GT(failed, int(copies.size()) / 2);
}

TEST(CorruptFrames, ClearMessagesForTheUsualDamage) {
    const fs::path dir = scratchDir("corrupt_msg");
    const std::string original = (dir / "real_0001.vdb").string();
    sph::test::writeRealFrame(original);
    const std::string bytes = sph::test::readBytes(original);
    const std::string cut = (dir / "cut.vdb").string();
    sph::test::writeBytes(cut, bytes.substr(0, bytes.size() / 2));
    // A grid whose end lies past the file's end (which one depends on the cut).
    const std::string message = readAndMesh(cut);
    EXPECT_EQ(0u, message.find(cut + ": not a readable VDB file: grid descriptor '")) << message;
    EXPECT_NE(std::string::npos,
              message.find("past the end of the file (" + std::to_string(bytes.size() / 2) +
                           " bytes; truncated?)"))
        << message;
    const std::string header = (dir / "header.vdb").string();
    sph::test::writeBytes(header, bytes.substr(0, 30));
    EXPECT_EQ(header + ": not a readable VDB file: header: 36 bytes at byte 21, past the end of "
                       "the file (30 bytes; truncated?)",
              readAndMesh(header));
    std::string zeroed = bytes;
    std::fill(zeroed.begin(), zeroed.begin() + 8, '\0');
    const std::string magic = (dir / "magic.vdb").string();
    sph::test::writeBytes(magic, zeroed);
    EXPECT_EQ(magic + ": not a readable VDB file: not a VDB file (no VDB magic number)",
              readAndMesh(magic));
}

namespace {

/// sph_surface with @a args (a shell line), stdout and stderr together in `out`.
sph::test::CommandResult runSurface(const std::string& args) {
    return sph::test::runShell(sph::test::quote(SPH_SURFACE_EXE) + " " + args,
                               sph::test::Output::Merged, 120);
}

std::size_t faces(const fs::path& mesh) {
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFile(mesh.string(), 0);
    std::size_t n = 0;
    for (unsigned m = 0; scene && m < scene->mNumMeshes; ++m)
        n += scene->mMeshes[m]->mNumFaces;
    return n;
}

} // namespace

TEST(CorruptFrames, SphSurfaceMeshesTheGoodFramesAndNamesEveryBadOne) {
    const fs::path dir = scratchDir("corrupt_cli");
    const fs::path frames = dir / "frames", out = dir / "meshes";
    fs::create_directories(frames);
    for (int f = 1; f <= 6; ++f)
        sph::test::writeRealFrame((frames / ("f_000" + std::to_string(f) + ".vdb")).string(),
                                  0.01f * float(f), f);
    const std::string bytes = sph::test::readBytes((frames / "f_0002.vdb").string());
    sph::test::writeBytes((frames / "f_0002.vdb").string(), bytes.substr(0, bytes.size() / 3));
    std::string zeroed = bytes;
    std::fill(zeroed.begin() + 57, zeroed.begin() + 257, '\0'); // the file metadata
    sph::test::writeBytes((frames / "f_0004.vdb").string(), zeroed);
    sph::test::writeBytes((frames / "f_0005.vdb").string(), "");

    const auto r = runSurface("'" + frames.string() + "'/f_000*.vdb -o '" + out.string() + "'");
    EXPECT_EQ(2, r.exitCode) << r.out;
    for (int f : {2, 4, 5}) {
        const std::string name = (frames / ("f_000" + std::to_string(f) + ".vdb")).string();
        EXPECT_NE(std::string::npos, r.out.find(name + ": ")) << r.out;
    }
    EXPECT_NE(std::string::npos, r.out.find("6 frames (3 failed)")) << r.out;
    // The good frames' meshes, whole; nothing else (no mesh of a bad frame, no temporary).
    EXPECT_EQ((std::vector<std::string>{"f_0001.ply", "f_0003.ply", "f_0006.ply"}),
              sph::test::listFiles(out));
    for (const char* name : {"f_0001.ply", "f_0003.ply", "f_0006.ply"})
        EXPECT_GT(faces(out / name), 100u) << name;
}

TEST(CorruptFrames, SphSurfaceAnisotropicNeedsTheFramesPointsAndNamesThem) {
    const fs::path dir = scratchDir("anisotropic_cli");
    const fs::path frames = dir / "frames", out = dir / "meshes";
    fs::create_directories(frames / "points");
    // A frame with its points file, as sph_sim writes them.
    std::vector<float> pos;
    for (int i = 0; i < 8; ++i)
        for (int j = 0; j < 8; ++j)
            for (int k = 0; k < 8; ++k)
                pos.insert(pos.end(), {0.02f * i, 0.02f * j, 0.02f * k});
    sph::volume::ParticleView view;
    view.count = pos.size() / 3;
    view.positions = pos.data();
    sph::volume::RasterSettings settings;
    settings.voxelSize = 0.01f;
    settings.supportRadius = 0.04f;
    settings.particleMass = 0.008f;
    settings.particleSpacing = 0.02f;
    sph::volume::WriteOptions options;
    options.pointsPath = (frames / "points" / "f_0001.vdb").string();
    sph::volume::writeFrame((frames / "f_0001.vdb").string(), view, settings, {}, options);

    const std::string args = "'" + (frames / "f_0001.vdb").string() + "' -o '" + out.string() + "'";
    const auto iso = runSurface(args);
    ASSERT_EQ(0, iso.exitCode) << iso.out;
    const std::size_t isoFaces = faces(out / "f_0001.ply");
    fs::remove(out / "f_0001.ply");
    const auto aniso = runSurface(args + " --kernel anisotropic");
    ASSERT_EQ(0, aniso.exitCode) << aniso.out;
    // The flat faces of the block become flatter: another mesh, of about the same size.
    const std::size_t anisoFaces = faces(out / "f_0001.ply");
    EXPECT_NE(isoFaces, anisoFaces);
    EXPECT_GT(anisoFaces, isoFaces / 2);
    // The settings reach the kernels: without the smoothing, another mesh.
    const std::string smoothed = sph::test::readBytes((out / "f_0001.ply").string());
    ASSERT_EQ(0, runSurface(args + " --kernel anisotropic --anisotropy-smoothing 0").exitCode);
    EXPECT_NE(smoothed, sph::test::readBytes((out / "f_0001.ply").string()));
    fs::remove(out / "f_0001.ply");

    // A truncated points file: named, no mesh.
    const std::string points = options.pointsPath;
    const std::string bytes = sph::test::readBytes(points);
    sph::test::writeBytes(points, bytes.substr(0, bytes.size() / 2));
    const auto broken = runSurface(args + " --kernel anisotropic");
    EXPECT_EQ(2, broken.exitCode) << broken.out;
    EXPECT_NE(std::string::npos, broken.out.find(points + ": ")) << broken.out;
    EXPECT_FALSE(fs::exists(out / "f_0001.ply"));
    // No points file at all (a run with --no-points).
    fs::remove(points);
    const auto missing = runSurface(args + " --kernel anisotropic");
    EXPECT_EQ(2, missing.exitCode) << missing.out;
    EXPECT_NE(std::string::npos, missing.out.find(points + " does not exist")) << missing.out;
    EXPECT_FALSE(fs::exists(out / "f_0001.ply"));
}
