#pragma once
// What the libFuzzer targets share (fuzz_vdb, fuzz_points): a finding aborts with a message,
// the input goes through a real file as in the tools, and allocations over 1 GB throw
// std::bad_alloc as in a normal build. Include it in one translation unit an executable: it
// defines the replaceable operator new and delete.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <new>
#include <string>

#include <unistd.h>

namespace sph::fuzz {

/// Set by writeInput(): the target's name, for messages.
inline std::string& targetName() {
    static std::string name = "fuzz";
    return name;
}

[[noreturn]] inline void finding(const std::string& what) {
    std::fprintf(stderr, "%s: %s\n", targetName().c_str(), what.c_str());
    std::abort();
}

/// The input file: one per process, in TMPDIR, removed at exit.
inline const std::string& inputPath() {
    static const std::string path = [] {
        const char* dir = std::getenv("TMPDIR");
        return std::string(dir && *dir ? dir : "/tmp") + "/" + targetName() + "_" +
               std::to_string(::getpid()) + ".vdb";
    }();
    return path;
}

struct RemoveAtExit {
    ~RemoveAtExit() { std::remove(inputPath().c_str()); }
};

/// Writes the fuzzer's input to inputPath() and returns that path; @a target names the
/// target in messages and in the file's name.
inline const std::string& writeInput(const std::uint8_t* data, std::size_t size,
                                     const char* target) {
    static RemoveAtExit remove;
    targetName() = target;
    std::ofstream f(inputPath(), std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(data), std::streamsize(size));
    if (!f)
        finding("cannot write " + inputPath());
    return inputPath();
}

} // namespace sph::fuzz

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
