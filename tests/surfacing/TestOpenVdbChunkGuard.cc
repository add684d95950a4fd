// The checked chunk readers of surfacing/OpenVdbChunkGuard.cc: they are the ones libopenvdb
// calls (interposed), they read what OpenVDB's writers write (both codecs, raw and
// compressed chunks, skipping), and a chunk whose stored size disagrees with its node is an
// error that leaves the node's buffer alone; a frame with such a chunk (the heap overflow
// fuzz_vdb found in OpenVDB 10.0.1) is a FrameReadError naming the file, in-process and
// through sph_surface.
#include "TestHelpers.h"

#include <Files.h>

#include <surfacing/Errors.h>
#include <surfacing/OpenVdbChunkGuard.h>
#include <surfacing/VdbIO.h>

#include <gtest/gtest.h>
#include <openvdb/Exceptions.h>
#include <openvdb/io/Compression.h>
#include <openvdb/openvdb.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/lsan_interface.h>
#define SPH_HAVE_LSAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#include <sanitizer/lsan_interface.h>
#define SPH_HAVE_LSAN 1
#endif
#endif

using namespace sph::surfacing;
using sph::test::scratchDir;
namespace fs = std::filesystem;
namespace io = openvdb::io;

namespace {

using Reader = void (*)(std::istream&, char*, size_t);

struct Codec {
    const char* name;
    Reader read;
    void (*write)(std::ostream&, const std::vector<char>&);
};

void writeBlosc(std::ostream& os, const std::vector<char>& d) {
    io::bloscToStream(os, d.data(), sizeof(float), d.size() / sizeof(float));
}
void writeZip(std::ostream& os, const std::vector<char>& d) {
    io::zipToStream(os, d.data(), d.size());
}
const Codec kCodecs[] = {{"Blosc", &io::bloscFromStream, &writeBlosc},
                         {"zip", &io::unzipFromStream, &writeZip}};

/// 2048 bytes (a float leaf): constant floats (they compress) or random bytes (they do not).
std::vector<char> leafBytes(bool compressible, unsigned seed = 1) {
    std::vector<char> d(2048);
    std::mt19937 rng(seed);
    for (std::size_t i = 0; i < d.size(); ++i)
        d[i] = compressible ? char(i % 4 == 3 ? 0x3f : 0) : char(rng());
    return d;
}

std::string chunk(const Codec& c, const std::vector<char>& data) {
    std::ostringstream os;
    c.write(os, data);
    return os.str();
}

std::int64_t storedSize(const std::string& chunk) {
    std::int64_t n;
    std::memcpy(&n, chunk.data(), 8);
    return n;
}

std::string withStoredSize(std::string chunk, std::int64_t n) {
    std::memcpy(chunk.data(), &n, 8);
    return chunk;
}

/// Reads @a bytes as one chunk of @a numBytes into a buffer with a guard zone behind it;
/// returns the error message ("" if none) and fails the test if the guard zone changed.
std::string readChunk(const Codec& c, const std::string& bytes, std::size_t numBytes,
                      std::vector<char>* out = nullptr) {
    constexpr std::size_t kGuard = 1 << 16;
    std::vector<char> buffer(numBytes + kGuard, char(0x5a));
    std::istringstream is(bytes);
    std::string error;
    try {
        c.read(is, buffer.data(), numBytes);
    } catch (const openvdb::Exception& e) {
        error = e.what();
    }
    for (std::size_t i = numBytes; i < buffer.size(); ++i) {
        if (buffer[i] != char(0x5a)) {
            ADD_FAILURE() << c.name << ": wrote past the " << numBytes << "-byte buffer";
            break;
        }
    }
    if (out)
        out->assign(buffer.begin(), buffer.begin() + std::ptrdiff_t(numBytes));
    return error;
}

/// A float grid "density" of 8 leaves of random values, written with @a compression.
openvdb::FloatGrid::Ptr writeRandomGrid(const std::string& path, std::uint32_t compression,
                                        bool half = false) {
    auto grid = test::emptyFog(0.01);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> value(0.1f, 1.0f);
    auto acc = grid->getAccessor();
    for (int leaf = 0; leaf < 8; ++leaf)
        for (int i = 0; i < 8; ++i)
            for (int j = 0; j < 8; ++j)
                for (int k = 0; k < 8; ++k)
                    acc.setValueOn(openvdb::Coord(8 * leaf + i, j, k), value(rng));
    grid->setSaveFloatAsHalf(half);
    openvdb::io::File file(path);
    file.setCompression(compression);
    file.write({grid});
    file.close();
    return grid;
}

std::string readBytes(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), {});
}

/// The offset of the stored size of the first Blosc chunk of a node's @a nodeBytes (the
/// size, then a Blosc header that says @a nodeBytes in that many compressed bytes).
std::size_t firstBloscChunk(const std::string& bytes, std::uint32_t nodeBytes) {
    for (std::size_t i = 0; i + 8 + 16 <= bytes.size(); ++i) {
        std::int64_t stored;
        std::uint32_t nbytes, cbytes;
        std::memcpy(&stored, bytes.data() + i, 8);
        std::memcpy(&nbytes, bytes.data() + i + 8 + 4, 4);
        std::memcpy(&cbytes, bytes.data() + i + 8 + 12, 4);
        if (stored >= 16 && stored <= std::int64_t(nodeBytes) + 16 && nbytes == nodeBytes &&
            cbytes == stored && bytes[i + 8] == 2 /* Blosc format version */)
            return i;
    }
    return std::string::npos;
}

/// A frame whose first Blosc chunk of @a nodeBytes says "8192 bytes stored uncompressed":
/// OpenVDB 10.0.1's own reader copies 8192 bytes into the node's buffer of @a nodeBytes.
/// With 0, the chunk is an internal node's active tile values (none here), read by
/// InternalNode::readTopology inside libopenvdb.so (the case fuzz_vdb found); with 2048, a
/// leaf's values.
std::string writeOverflowingFrame(const fs::path& dir, std::uint32_t nodeBytes) {
    const std::string path = (dir / ("overflow" + std::to_string(nodeBytes) + "_0001.vdb")).string();
    writeRandomGrid(path, io::COMPRESS_BLOSC | io::COMPRESS_ACTIVE_MASK);
    std::string bytes = readBytes(path);
    const std::size_t at = firstBloscChunk(bytes, nodeBytes);
    EXPECT_NE(std::string::npos, at);
    EXPECT_GT(bytes.size(), at + 8192 + 8) << "the overflow needs 8192 bytes to copy";
    if (at != std::string::npos) {
        const std::int64_t raw = -8192;
        std::memcpy(bytes.data() + at, &raw, 8);
    }
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
    return path;
}

std::string overflowMessage(std::uint32_t nodeBytes) {
    return "corrupt Blosc chunk: stored uncompressed with 8192 bytes where the node holds " +
           std::to_string(nodeBytes) + " bytes";
}

} // namespace

#if OPENVDB_LIBRARY_MAJOR_VERSION_NUMBER == 10
TEST(OpenVdbChunkGuard, InterposesLibopenvdbsReaders) {
    // Both symbols are exported from this executable and found before libopenvdb's.
    EXPECT_TRUE(openVdbChunkGuardInstalled());
}
#endif

TEST(OpenVdbChunkGuard, ReadsWhatOpenVdbWritesAndSkipsIt) {
    for (const Codec& c : kCodecs) {
        for (bool compressible : {true, false}) {
            SCOPED_TRACE(std::string(c.name) + (compressible ? " compressible" : " random"));
            const std::vector<char> data = leafBytes(compressible);
            const std::string bytes = chunk(c, data);
            // Constant data is stored compressed; random bytes raw by zip, compressed (as a
            // copy) by Blosc.
            if (compressible || std::string(c.name) == "Blosc")
                EXPECT_GT(storedSize(bytes), 0);
            else
                EXPECT_EQ(-2048, storedSize(bytes));
            std::vector<char> got;
            EXPECT_EQ("", readChunk(c, bytes + "tail", data.size(), &got));
            EXPECT_EQ(data, got);
            // A null buffer skips the chunk: the stream is left at the next one.
            std::istringstream is(bytes + "tail");
            c.read(is, nullptr, data.size());
            std::string rest;
            is >> rest;
            EXPECT_EQ("tail", rest);
        }
    }
    // A raw chunk is read as such by either codec.
    const std::vector<char> data = leafBytes(false);
    std::string raw(8, '\0');
    raw = withStoredSize(raw, -2048) + std::string(data.begin(), data.end());
    for (const Codec& c : kCodecs) {
        std::vector<char> got;
        EXPECT_EQ("", readChunk(c, raw, data.size(), &got)) << c.name;
        EXPECT_EQ(data, got) << c.name;
    }
}

TEST(OpenVdbChunkGuard, RawChunkOfTheWrongSizeIsAnErrorAndNotCopied) {
    std::string raw = withStoredSize(std::string(8, '\0'), -8192) + std::string(8192, 'x');
    for (const Codec& c : kCodecs) {
        const std::string name = c.name;
        EXPECT_EQ("RuntimeError: corrupt " + name + " chunk: stored uncompressed with 8192 "
                  "bytes where the node holds 2048 bytes", readChunk(c, raw, 2048));
        EXPECT_EQ("RuntimeError: corrupt " + name + " chunk: stored uncompressed with 8192 "
                  "bytes where the node holds 2048 bytes",
                  [&] {
                      std::istringstream is(raw);
                      try {
                          c.read(is, nullptr, 2048); // skipping checks the size too
                      } catch (const openvdb::RuntimeError& e) {
                          return std::string(e.what());
                      }
                      return std::string();
                  }());
        EXPECT_NE("", readChunk(c, withStoredSize(raw, -1024), 2048)) << c.name;
        EXPECT_EQ("RuntimeError: corrupt " + name + " chunk: stored uncompressed with an "
                  "impossible size where the node holds 2048 bytes",
                  readChunk(c, withStoredSize(raw, std::numeric_limits<std::int64_t>::min()),
                            2048));
        // The right size, but the stream ends early.
        EXPECT_EQ("IoError: stream ended inside a " + std::string(c.name) +
                      " chunk of 2048 bytes (truncated?)",
                  readChunk(c, withStoredSize(raw, -2048).substr(0, 1000), 2048));
        EXPECT_EQ("IoError: stream ended reading the size of a " + std::string(c.name) +
                      " chunk",
                  readChunk(c, raw.substr(0, 5), 2048));
    }
}

TEST(OpenVdbChunkGuard, CompressedChunkMustDecompressToTheNodesSize) {
    for (const Codec& c : kCodecs) {
        SCOPED_TRACE(c.name);
        const std::string name = c.name;
        const std::string bytes = chunk(c, leafBytes(true));
        // The same chunk read into a smaller and a larger node.
        EXPECT_NE("", readChunk(c, bytes, 1024));
        EXPECT_NE("", readChunk(c, bytes, 4096));
        // A stored size far beyond what 2048 bytes can compress to (no allocation of it).
        EXPECT_EQ("RuntimeError: corrupt " + name + " chunk: 4611686018427387904 compressed "
                  "bytes for 2048 bytes of data (at most " +
                      // zlib's compressBound(2048), Blosc's 2048 + BLOSC_MAX_OVERHEAD
                      std::to_string(name == "zip" ? 2048 + 13 : 2048 + 16) +
                      ")",
                  readChunk(c, withStoredSize(bytes, std::int64_t(1) << 62), 2048));
        // Truncated compressed data.
        EXPECT_NE("", readChunk(c, bytes.substr(0, bytes.size() - 3), 2048));
        // Every single-byte corruption of the compressed bytes reads exactly 2048 bytes or
        // fails, never writing past the buffer (checked by readChunk).
        for (std::size_t i = 8; i < bytes.size(); ++i) {
            std::string bad = bytes;
            bad[i] = char(bad[i] ^ 0xff);
            readChunk(c, bad, 2048);
        }
    }
}

TEST(OpenVdbChunkGuard, FramesOfEveryCompressionReadBackExactly) {
    const fs::path dir = scratchDir("chunk_guard_roundtrip");
    const std::pair<const char*, std::uint32_t> modes[] = {
        {"none", io::COMPRESS_NONE},
        {"zip", io::COMPRESS_ZIP | io::COMPRESS_ACTIVE_MASK},
        {"blosc", io::COMPRESS_BLOSC | io::COMPRESS_ACTIVE_MASK},
        {"blosc_half", io::COMPRESS_BLOSC | io::COMPRESS_ACTIVE_MASK}};
    for (const auto& [name, compression] : modes) {
        SCOPED_TRACE(name);
        const std::string path = (dir / (std::string(name) + "_0001.vdb")).string();
        const bool half = std::string(name) == "blosc_half";
        const openvdb::FloatGrid::Ptr written = writeRandomGrid(path, compression, half);
        const openvdb::FloatGrid::Ptr read = readFloatGrid(path, "density");
        ASSERT_EQ(written->activeVoxelCount(), read->activeVoxelCount());
        auto acc = read->getConstAccessor();
        for (auto it = written->cbeginValueOn(); it; ++it) {
            const float want = half ? float(openvdb::math::half(*it)) : *it;
            ASSERT_EQ(want, acc.getValue(it.getCoord())) << it.getCoord();
        }
    }
}

TEST(OpenVdbChunkGuard, FrameWithAnOversizedRawChunkIsAFrameReadError) {
    const fs::path dir = scratchDir("chunk_guard_frame");
    for (std::uint32_t nodeBytes : {0u, 2048u}) {
        const std::string path = writeOverflowingFrame(dir, nodeBytes);
        try {
            readFloatGrid(path, "density");
            ADD_FAILURE() << "read a frame with a corrupt chunk size";
        } catch (const FrameReadError& e) {
            EXPECT_EQ(path, e.file());
            EXPECT_EQ(path + ": grid 'density': truncated or corrupt: RuntimeError: " +
                          overflowMessage(nodeBytes),
                      e.what());
        }
    }
}

TEST(OpenVdbChunkGuard, LibopenvdbsOwnTreeReadersCallTheCheckedOnes) {
    // The corrupt frame with its grid's type renamed to Int32 (same value size and layout):
    // this program never makes an Int32 grid, so io::File reads it with the tree readers
    // inside libopenvdb.so, which call the chunk reader through the library's PLT.
    const fs::path dir = scratchDir("chunk_guard_library");
    std::string bytes = readBytes(writeOverflowingFrame(dir, 0));
    const std::string from = "Tree_float_5_4_3", to = "Tree_int32_5_4_3";
    const std::size_t type = bytes.find(from);
    ASSERT_NE(std::string::npos, type);
    bytes.replace(type, from.size(), to);
    ASSERT_EQ(std::string::npos, bytes.find(from));
    const std::string path = (dir / "ints.vdb").string();
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
    openvdb::io::File file(path);
    file.open(/*delayLoad=*/false);
#ifdef SPH_HAVE_LSAN
    // libopenvdb's tree reader leaks the node it was reading when the read throws (OpenVDB
    // 10.0.1, inside the library: no frame of ours to suppress by); that is expected here.
    __lsan::ScopedDisabler openVdbLeaksOnThrow;
#endif
    try {
        const openvdb::GridBase::Ptr grid = file.readGrid("density");
        ADD_FAILURE() << "read a " << grid->type() << " grid with a corrupt chunk size";
    } catch (const openvdb::RuntimeError& e) {
        EXPECT_EQ("RuntimeError: " + overflowMessage(0), e.what());
    }
}

#ifdef SPH_SURFACE_EXE
TEST(OpenVdbChunkGuard, SphSurfaceNamesTheFrameWithAnOversizedRawChunk) {
    // The message is the guard's own: sph_surface's libopenvdb calls our reader.
    const fs::path dir = scratchDir("chunk_guard_cli");
    const std::string path = writeOverflowingFrame(dir, 0);
    const std::string log = (dir / "log.txt").string();
    const std::string cmd = std::string("timeout 120 '") + SPH_SURFACE_EXE + "' '" + path +
                            "' -o '" + (dir / "meshes").string() + "' >'" + log + "' 2>&1";
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status)) << cmd;
    const std::string output = readBytes(log);
    EXPECT_EQ(2, WEXITSTATUS(status)) << output;
    EXPECT_NE(std::string::npos, output.find(path + ": grid 'density': truncated or corrupt: "
                                                    "RuntimeError: " + overflowMessage(0)))
        << output;
}
#endif
