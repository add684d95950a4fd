/// @file VdbStructure.cc
#include "volume/VdbStructure.h"

#include <openvdb/io/GridDescriptor.h>
#include <openvdb/version.h>

#include <utility>

namespace sph::volume {

std::string printableName(const std::string& s) {
    std::string out;
    for (char c : s.substr(0, 64))
        out += (c >= 32 && c < 127) ? c : '?';
    return s.size() > 64 ? out + "..." : out;
}

namespace {



/// Walks the parts of a frame file that OpenVDB sizes its allocations from (header, metadata,
/// grid descriptors, the grid's own metadata) and checks every count and length against the
/// bytes left in the file, before OpenVDB reads them.
class Walker {
public:
    Walker(std::istream& is, std::uint64_t size) : mIs(is), mSize(size) {}

    std::uint64_t pos() const { return mPos; }
    std::uint64_t left() const { return mSize - mPos; }

    void seek(std::uint64_t pos, const std::string& what) {
        if (pos > mSize)
            fail(what + " at byte " + std::to_string(pos) + ", past the end of the file (" +
                 std::to_string(mSize) + " bytes)");
        mIs.seekg(std::streamoff(pos));
        mPos = pos;
    }
    void bytes(void* out, std::uint64_t n, const std::string& what) {
        if (n > left())
            fail(what + ": " + std::to_string(n) + " bytes at byte " + std::to_string(mPos) +
                 ", past the end of the file (" + std::to_string(mSize) + " bytes; truncated?)");
        mIs.read(static_cast<char*>(out), std::streamsize(n));
        mPos += n;
    }
    void skip(std::uint64_t n, const std::string& what) {
        if (n > left())
            fail(what + ": " + std::to_string(n) + " bytes at byte " + std::to_string(mPos) +
                 ", past the end of the file (" + std::to_string(mSize) + " bytes; truncated?)");
        seek(mPos + n, what);
    }
    template <typename T> T value(const std::string& what) {
        T v;
        bytes(&v, sizeof(T), what);
        return v;
    }
    std::string string(const std::string& what) {
        const auto n = value<std::uint32_t>(what + " length");
        if (n > left())
            fail(what + ": length " + std::to_string(n) + " at byte " + std::to_string(mPos - 4) +
                 " runs past the end of the file (" + std::to_string(mSize) + " bytes)");
        std::string s(n, '\0');
        bytes(s.data(), n, what);
        return s;
    }

    /// A MetaMap (MetaMap::readMeta): count, then name, type name, byte size and value each.
    void metaMap(const std::string& where) {
        const auto count = value<std::uint32_t>(where + " metadata count");
        // Each entry needs at least 12 bytes (three lengths).
        if (std::uint64_t(count) * 12 > left())
            fail(where + " metadata: " + std::to_string(count) + " entries cannot fit in the " +
                 std::to_string(left()) + " bytes left");
        for (std::uint32_t i = 0; i < count; ++i) {
            const std::string name = string(where + " metadata name");
            const std::string what = where + " metadata '" + printable(name) + "'";
            if (name.empty())
                fail(what + ": empty name");
            const std::string type = string(what + " type");
            const auto size = value<std::uint32_t>(what + " size");
            if (const std::uint32_t fixed = fixedSize(type); fixed && size != fixed)
                fail(what + " of type " + printable(type) + ": size " + std::to_string(size) +
                     ", expected " + std::to_string(fixed));
            skip(size, what);
        }
    }

    [[noreturn]] static void fail(const std::string& what) { throw VdbStructureError(what); }

    static std::string printable(const std::string& s) { return printableName(s); }

private:
    /// The value size of the metadata types whose reader ignores the stored size.
    static std::uint32_t fixedSize(const std::string& type) {
        static const std::pair<const char*, std::uint32_t> kSizes[] = {
            {"bool", 1},   {"int32", 4},  {"int64", 8},  {"float", 4},   {"double", 8},
            {"vec2i", 8},  {"vec2s", 8},  {"vec2d", 16}, {"vec3i", 12},  {"vec3s", 12},
            {"vec3d", 24}, {"vec4i", 16}, {"vec4s", 16}, {"vec4d", 32},  {"mat4s", 64},
            {"mat4d", 128}};
        for (const auto& [name, size] : kSizes)
            if (type == name)
                return size;
        return 0;
    }

    std::istream& mIs;
    std::uint64_t mSize;
    std::uint64_t mPos = 0;
};

} // namespace

// Mirrors Archive::readHeader, MetaMap::readMeta and GridDescriptor::read.
void checkVdbStructure(std::istream& is, std::uint64_t size, const std::string& gridName) {
    Walker w(is, size);
    if (w.value<std::int64_t>("header") != openvdb::OPENVDB_MAGIC)
        Walker::fail("not a VDB file (no VDB magic number)");
    const auto version = w.value<std::uint32_t>("header");
    if (version < openvdb::OPENVDB_FILE_VERSION_NODE_MASK_COMPRESSION ||
        version > openvdb::OPENVDB_FILE_VERSION) {
        Walker::fail("file format version " + std::to_string(version) + " is not supported (" +
                     std::to_string(openvdb::OPENVDB_FILE_VERSION_NODE_MASK_COMPRESSION) + " to " +
                     std::to_string(openvdb::OPENVDB_FILE_VERSION) + ")");
    }
    w.skip(8, "header"); // library major and minor version
    const char hasOffsets = w.value<char>("header");
    if (!hasOffsets)
        Walker::fail("a VDB stream without grid offsets (written by io::Stream); only "
                     "seekable files (io::File) are read");
    w.skip(36, "header"); // UUID
    w.metaMap("file");
    const auto count = w.value<std::int32_t>("grid count");
    if (count < 0 || std::uint64_t(count) * 36 > w.left())
        Walker::fail("grid count " + std::to_string(count) + " cannot fit in the " +
                     std::to_string(w.left()) + " bytes left");
    bool found = false;
    std::uint64_t gridPos = 0, endPos = 0;
    for (std::int32_t i = 0; i < count; ++i) {
        const std::string unique = w.string("grid descriptor name");
        const std::string what = "grid descriptor '" + Walker::printable(unique) + "'";
        const std::string type = w.string(what + " type");
        w.string(what + " instance parent");
        const auto gp = w.value<std::int64_t>(what + " offsets");
        const auto bp = w.value<std::int64_t>(what + " offsets");
        const auto ep = w.value<std::int64_t>(what + " offsets");
        if (ep > 0 && std::uint64_t(ep) > size)
            Walker::fail(what + ": the grid ends at byte " + std::to_string(ep) +
                         ", past the end of the file (" + std::to_string(size) +
                         " bytes; truncated?)");
        if (gp < 0 || bp < gp || ep < bp || std::uint64_t(gp) < w.pos())
            Walker::fail(what + ": grid offsets " + std::to_string(gp) + ", " +
                         std::to_string(bp) + ", " + std::to_string(ep) +
                         " are not in order inside the file (" + std::to_string(size) +
                         " bytes)");
        if (!found && openvdb::io::GridDescriptor::stripSuffix(unique) == gridName) {
            found = true;
            gridPos = std::uint64_t(gp);
            endPos = std::uint64_t(ep);
        }
        w.seek(std::uint64_t(ep), what + " end");
    }
    if (!found)
        return; // reported by the caller with the list of grids
    // The grid: compression flags, then its metadata (then transform and tree, which OpenVDB
    // reads from a stream that throws at the end of the grid's bytes).
    w.seek(gridPos, "grid '" + gridName + "'");
    w.skip(4, "grid '" + gridName + "' compression");
    w.metaMap("grid '" + gridName + "'");
    if (w.pos() > endPos)
        Walker::fail("grid '" + gridName + "': its metadata runs past the grid's end");
}

} // namespace sph::volume
