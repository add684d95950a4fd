/// @file OpenVdbChunkGuard.cc
/// Checked definitions of openvdb::io::bloscFromStream and openvdb::io::unzipFromStream for
/// OpenVDB 10.x, which replace the library's own in every program that reads frame files.
///
/// Why: OpenVDB 10.0.1 (Debian 12's libopenvdb.so.10.0) reads a stored chunk's Int64 size and,
/// when it is <= 0 ("stored uncompressed, -size bytes follow"), copies -size bytes into the
/// node's buffer of numBytes without comparing the two; a corrupt size overwrites the heap
/// (fuzz_vdb found it in under a minute; docs/robustness.md, "Fuzzing and corrupt input").
/// A compressed chunk's size is also trusted for an allocation. Two kinds of caller reach
/// these functions: the tree readers that our own code instantiates from OpenVDB's templates
/// (the float grids we read) bind to this file's definitions when the executable is linked;
/// the readers compiled into libopenvdb.so call them through the library's PLT, and since
/// the library is not linked with -Bsymbolic, definitions exported by the executable
/// interpose them there too. surfacing/CMakeLists.txt enables the definitions only for OpenVDB
/// 10.x (the chunk format below was checked against that release) and gives every executable that
/// links sph::surfacing `-u` (the object is always linked) and `--export-dynamic-symbol` for
/// both names; openVdbChunkGuardInstalled() checks at run time that the interposition holds.
///
/// The chunk format, as io::zipToStream and io::bloscToStream write it: an Int64 n, then
/// - n <= 0: -n bytes of raw data, and -n is the chunk's whole size (numBytes);
/// - n > 0: n bytes of zlib (compress2) or Blosc (blosc_compress_ctx) data that decompress to
///   exactly numBytes. The writers store data compressed only when that is smaller (zlib) or
///   when Blosc succeeds (at most numBytes + BLOSC_MAX_OVERHEAD bytes).
/// A null @a data means the caller skips the chunk. Every size is checked against numBytes,
/// which the caller knows from the tree's own structure, before anything is allocated, read
/// or decompressed, so no size from the file reaches an allocation or a copy unchecked.
/// Writing is untouched: only the readers are replaced.

#include "OpenVdbChunkGuard.h"

#ifndef SPH_OPENVDB_CHUNK_GUARD
namespace sph::surfacing {
bool openVdbChunkGuardInstalled() { return false; }
} // namespace sph::surfacing
#else

#include <openvdb/Exceptions.h>
#include <openvdb/io/Compression.h>

#include <blosc.h>
#include <zlib.h>

#include <dlfcn.h>

#include <cstdint>
#include <ios>
#include <istream>
#include <limits>
#include <memory>
#include <string>

#if OPENVDB_LIBRARY_MAJOR_VERSION_NUMBER != 10
#error "OpenVdbChunkGuard.cc implements OpenVDB 10's chunk format; check it for this release"
#endif

namespace {

using openvdb::Int64;

std::string plural(std::uint64_t n, const char* unit) {
    return std::to_string(n) + " " + unit + (n == 1 ? "" : "s");
}

/// The chunk's stored size; the stream must have delivered all 8 bytes.
Int64 readChunkSize(std::istream& is, const char* codec) {
    Int64 n = 0;
    is.read(reinterpret_cast<char*>(&n), sizeof(n));
    if (!is.good() || is.gcount() != std::streamsize(sizeof(n)))
        OPENVDB_THROW(openvdb::IoError,
                      std::string("stream ended reading the size of a ") + codec + " chunk");
    return n;
}

/// @a n bytes into @a out, all of them or an IoError.
void readExactly(std::istream& is, char* out, std::uint64_t n, const char* codec) {
    is.read(out, std::streamsize(n));
    if (!is.good() || std::uint64_t(is.gcount()) != n)
        OPENVDB_THROW(openvdb::IoError, std::string("stream ended inside a ") + codec +
                                            " chunk of " + plural(n, "byte") + " (truncated?)");
}

/// Past @a n bytes of the stream.
void skipBytes(std::istream& is, std::uint64_t n, const char* codec) {
    is.seekg(std::streamoff(n), std::ios_base::cur);
    if (!is.good())
        OPENVDB_THROW(openvdb::IoError, std::string("cannot skip a ") + codec + " chunk of " +
                                            plural(n, "byte"));
}

/// Handles a chunk stored uncompressed (@a stored <= 0); both codecs write it the same way.
void readRawChunk(std::istream& is, char* data, std::size_t numBytes, Int64 stored,
                  const char* codec) {
    // -INT64_MIN does not exist; any other -stored is a size to compare.
    if (stored == std::numeric_limits<Int64>::min() || std::uint64_t(-stored) != numBytes) {
        OPENVDB_THROW(openvdb::RuntimeError,
                      std::string("corrupt ") + codec + " chunk: stored uncompressed with " +
                          (stored == std::numeric_limits<Int64>::min()
                               ? std::string("an impossible size")
                               : plural(std::uint64_t(-stored), "byte")) +
                          " where the node holds " + plural(numBytes, "byte"));
    }
    if (data == nullptr)
        skipBytes(is, numBytes, codec);
    else
        readExactly(is, data, numBytes, codec);
}

/// A compressed chunk of @a stored > 0 bytes must be at most @a bound bytes long.
void checkCompressedSize(Int64 stored, std::uint64_t bound, std::size_t numBytes,
                         const char* codec) {
    if (std::uint64_t(stored) > bound) {
        OPENVDB_THROW(openvdb::RuntimeError,
                      std::string("corrupt ") + codec + " chunk: " +
                          plural(std::uint64_t(stored), "compressed byte") + " for " +
                          plural(numBytes, "byte") + " of data (at most " +
                          std::to_string(bound) + ")");
    }
}

/// The @a stored compressed bytes of a chunk, already checked by checkCompressedSize.
std::unique_ptr<char[]> readCompressed(std::istream& is, Int64 stored, const char* codec) {
    std::unique_ptr<char[]> buffer(new char[std::size_t(stored)]);
    readExactly(is, buffer.get(), std::uint64_t(stored), codec);
    return buffer;
}

} // namespace

namespace openvdb {
OPENVDB_USE_VERSION_NAMESPACE
namespace OPENVDB_VERSION_NAME {
namespace io {

void bloscFromStream(std::istream& is, char* data, size_t numBytes) {
    const char* codec = "Blosc";
    const Int64 stored = readChunkSize(is, codec);
    if (stored <= 0)
        return readRawChunk(is, data, numBytes, stored, codec);
    if (numBytes > std::size_t(BLOSC_MAX_BUFFERSIZE)) {
        OPENVDB_THROW(RuntimeError, "a Blosc chunk cannot hold " + plural(numBytes, "byte"));
    }
    checkCompressedSize(stored, std::uint64_t(numBytes) + BLOSC_MAX_OVERHEAD, numBytes, codec);
    if (data == nullptr)
        return skipBytes(is, std::uint64_t(stored), codec);
    if (stored < BLOSC_MIN_HEADER_LENGTH) {
        OPENVDB_THROW(RuntimeError, "corrupt Blosc chunk: " +
                                        plural(std::uint64_t(stored), "byte") +
                                        ", shorter than its header");
    }
    const std::unique_ptr<char[]> compressed = readCompressed(is, stored, codec);
    // The header's sizes against the chunk and the node, before Blosc touches the data.
    size_t decompressedSize = 0, compressedSize = 0, blockSize = 0;
    if (blosc_cbuffer_validate(compressed.get(), size_t(stored), &decompressedSize) != 0) {
        OPENVDB_THROW(RuntimeError, "corrupt Blosc chunk: its header does not fit its " +
                                        plural(std::uint64_t(stored), "byte"));
    }
    blosc_cbuffer_sizes(compressed.get(), &decompressedSize, &compressedSize, &blockSize);
    if (decompressedSize != numBytes || compressedSize > size_t(stored)) {
        OPENVDB_THROW(RuntimeError, "corrupt Blosc chunk: its header says " +
                                        plural(compressedSize, "byte") + " decompressing to " +
                                        plural(decompressedSize, "byte") +
                                        ", the chunk has " +
                                        plural(std::uint64_t(stored), "byte") +
                                        " and the node holds " + plural(numBytes, "byte"));
    }
    const int got = blosc_decompress_ctx(compressed.get(), data, numBytes, /*numinternalthreads=*/1);
    if (got < 0 || size_t(got) != numBytes) {
        OPENVDB_THROW(RuntimeError, "corrupt Blosc chunk: decompressing " +
                                        plural(std::uint64_t(stored), "byte") + " gave " +
                                        (got < 0 ? "error " + std::to_string(got)
                                                 : plural(std::uint64_t(got), "byte")) +
                                        ", expected " + plural(numBytes, "byte"));
    }
}

void unzipFromStream(std::istream& is, char* data, size_t numBytes) {
    const char* codec = "zip";
    const Int64 stored = readChunkSize(is, codec);
    if (stored <= 0)
        return readRawChunk(is, data, numBytes, stored, codec);
    static_assert(sizeof(uLong) >= sizeof(size_t), "zlib sizes must hold a size_t");
    // zlib's own bound on its output for numBytes of input (the writer stores compressed
    // data only when it is smaller than numBytes; the bound also admits other writers).
    checkCompressedSize(stored, compressBound(uLong(numBytes)), numBytes, codec);
    if (data == nullptr)
        return skipBytes(is, std::uint64_t(stored), codec);
    const std::unique_ptr<char[]> compressed = readCompressed(is, stored, codec);
    uLongf produced = uLongf(numBytes);
    const int status = uncompress(reinterpret_cast<Bytef*>(data), &produced,
                                  reinterpret_cast<const Bytef*>(compressed.get()), uLong(stored));
    // Z_OK only when the zlib stream ended within numBytes of output; it must fill them all.
    if (status != Z_OK || produced != numBytes) {
        const char* why = status == Z_OK ? nullptr : zError(status);
        OPENVDB_THROW(RuntimeError,
                      "corrupt zip chunk: decompressing " +
                          plural(std::uint64_t(stored), "byte") + " into " +
                          plural(numBytes, "byte") +
                          (status == Z_OK ? " gave " + plural(produced, "byte")
                                          : std::string(" failed (") + (why ? why : "zlib error") +
                                                ")"));
    }
}

} // namespace io
} // namespace OPENVDB_VERSION_NAME
} // namespace openvdb

namespace sph::surfacing {

bool openVdbChunkGuardInstalled() {
    // The first definition in the global lookup order is the one libopenvdb's PLT binds to.
    using Reader = void (*)(std::istream&, char*, size_t);
    const Reader ours[] = {&openvdb::io::bloscFromStream, &openvdb::io::unzipFromStream};
    const char* names[] = {SPH_OPENVDB_BLOSC_FROM_STREAM, SPH_OPENVDB_UNZIP_FROM_STREAM};
    for (int i = 0; i < 2; ++i) {
        if (::dlsym(RTLD_DEFAULT, names[i]) != reinterpret_cast<void*>(ours[i]))
            return false;
    }
    return true;
}

} // namespace sph::surfacing
#endif
