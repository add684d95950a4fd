// libFuzzer target: a frame file read and meshed as sph_surface does it (readFloatGrid of the
// "density" grid, then our marching cubes at the default iso value). The only errors allowed
// are FrameReadError (the file) and SettingsError (the grid does not suit the mesher); any
// other exception, a crash, a hang or a sanitizer report is a finding. The mesh must index
// only its own vertices and have one finite point and normal per vertex.
#include <surfacing/Errors.h>
#include <surfacing/MarchingCubes.h>
#include <surfacing/OpenVdbChunkGuard.h>
#include <surfacing/Surfacer.h>
#include <surfacing/VdbIO.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <new>
#include <string>

#include <unistd.h>

namespace {

[[noreturn]] void finding(const std::string& what) {
    std::fprintf(stderr, "fuzz_vdb: %s\n", what.c_str());
    std::abort();
}

/// The input goes through a real file, as in sph_surface: one per process, in TMPDIR.
const std::string& inputPath() {
    static const std::string path = [] {
        const char* dir = std::getenv("TMPDIR");
        return std::string(dir && *dir ? dir : "/tmp") + "/fuzz_vdb_" +
               std::to_string(::getpid()) + ".vdb";
    }();
    return path;
}

struct RemoveAtExit {
    ~RemoveAtExit() { std::remove(inputPath().c_str()); }
} gRemoveAtExit;

} // namespace

// OpenVDB allocates a compressed chunk's buffer from the size stored before it
// (io::bloscFromStream, io::unzipFromStream: new char[size]) before reading it. In a normal
// build an absurd size throws std::bad_alloc, which readFloatGrid reports as a FrameReadError;
// under ASan operator new aborts instead ("allocator is out of memory"). These replacements
// restore the normal behaviour for sizes over 1 GB (no frame chunk is near that: a chunk is
// one node's values) and leave every other allocation to ASan's malloc.
namespace {
constexpr std::size_t kHugeAllocation = std::size_t(1) << 30;
void* allocate(std::size_t size) {
    if (size > kHugeAllocation)
        throw std::bad_alloc();
    if (void* p = std::malloc(size ? size : 1))
        return p;
    throw std::bad_alloc();
}
} // namespace
void* operator new(std::size_t size) { return allocate(size); }
void* operator new[](std::size_t size) { return allocate(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
// The variants not replaced (nothrow, aligned) still come from ASan's operator new; freeing
// them here is right, but ASan would call it a mismatch.
extern "C" const char* __asan_default_options() { return "alloc_dealloc_mismatch=0"; }

// The target must run the chunk readers our tools run (surfacing/OpenVdbChunkGuard.cc).
extern "C" int LLVMFuzzerInitialize(int*, char***) {
#if OPENVDB_LIBRARY_MAJOR_VERSION_NUMBER == 10
    if (!sph::surfacing::openVdbChunkGuardInstalled())
        finding("the checked OpenVDB chunk readers are not the ones libopenvdb calls");
#endif
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    namespace surf = sph::surfacing;
    {
        std::ofstream f(inputPath(), std::ios::binary | std::ios::trunc);
        f.write(reinterpret_cast<const char*>(data), std::streamsize(size));
        if (!f)
            finding("cannot write " + inputPath());
    }
    try {
        const openvdb::FloatGrid::Ptr grid = surf::readFloatGrid(inputPath(), "density");
        const float iso = surf::defaultIsoValue(*grid);
        const surf::TriangleMesh mesh = surf::marchingCubes(*grid, surf::settingsFor(*grid, iso));
        if (mesh.normals.size() != mesh.points.size())
            finding("mesh with " + std::to_string(mesh.points.size()) + " points but " +
                    std::to_string(mesh.normals.size()) + " normals");
        for (std::size_t i = 0; i < mesh.points.size(); ++i) {
            for (int a = 0; a < 3; ++a) {
                if (!std::isfinite(mesh.points[i][a]) || !std::isfinite(mesh.normals[i][a]))
                    finding("vertex " + std::to_string(i) + " is not finite");
            }
        }
        for (const surf::Triangle& t : mesh.triangles) {
            for (std::uint32_t v : t) {
                if (v >= mesh.points.size())
                    finding("triangle index " + std::to_string(v) + " of " +
                            std::to_string(mesh.points.size()) + " points");
            }
        }
    } catch (const surf::FrameReadError& e) {
        if (e.file() != inputPath())
            finding(std::string("FrameReadError not naming the file: ") + e.what());
    } catch (const surf::SettingsError&) {
    } catch (const std::exception& e) {
        finding(std::string("not a FrameReadError: ") + e.what());
    }
    return 0;
}
