/// @file Checkpoint.cc
/// Layout (little-endian, as written on x86-64 and aarch64):
///   0  char[8]  "SPHSTATE"
///   8  u32      format version (kCheckpointFormatVersion)
///  12  u32      0 (reserved)
///  16  u64      total file size in bytes, checksum included
///  24  i32      frames completed
///  28  u32      length V of the version string
///  32  f64      simulated time, s
///  40  u64      particle count N
///  48  u32      length S of the scene JSON
///  52  u32      next particle id (format 2; 0 in format 1, where the ids are 0 .. N-1)
///  56  V bytes version, S bytes scene JSON, N x 3 f32 positions, N x 3 f32 velocities,
///      N u32 ids
///      (format 3) u32 field count F, then F times: u32 name length L, L bytes name,
///      N f32 values (the carried fields of ParticleFields.h)
/// end  u64      FNV-1a 64 of every byte before it

#include "Checkpoint.h"

#include "SceneReader.h"

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>

namespace sph {
namespace {

constexpr char kMagic[8] = {'S', 'P', 'H', 'S', 'T', 'A', 'T', 'E'};
constexpr std::size_t kHeaderBytes = 56;

std::uint64_t fnv1a(const unsigned char* data, std::size_t n) {
    std::uint64_t h = 14695981039346656037ull;
    for (std::size_t i = 0; i < n; ++i) {
        h ^= data[i];
        h *= 1099511628211ull;
    }
    return h;
}

template <typename T> void put(std::vector<unsigned char>& out, const T& value) {
    const auto* p = reinterpret_cast<const unsigned char*>(&value);
    out.insert(out.end(), p, p + sizeof(T));
}

void putBytes(std::vector<unsigned char>& out, const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    out.insert(out.end(), p, p + n);
}

template <typename T> T get(const std::vector<unsigned char>& in, std::size_t offset) {
    T value;
    std::memcpy(&value, in.data() + offset, sizeof(T));
    return value;
}

std::string errnoText(const char* what) {
    return std::string(what) + ": " + std::strerror(errno);
}

/// Writes all of @a bytes to @a fd, retrying short writes.
bool writeAll(int fd, const unsigned char* bytes, std::size_t n) {
    while (n > 0) {
        const ssize_t w = ::write(fd, bytes, n);
        if (w < 0) {
            if (errno == EINTR) continue;
            return false;
        }
        bytes += w;
        n -= static_cast<std::size_t>(w);
    }
    return true;
}

} // namespace

std::string checkpointSceneJson(const Scene& scene) {
    nlohmann::json j = nlohmann::json::parse(sceneToJsonText(scene));
    j.erase("description");
    if (j.contains("time")) j["time"].erase("frames");
    return j.dump(1);
}

namespace {

/// Keys added to the scene format after states were first written, removed where they hold
/// what their absence meant, so that a state of an older build compares equal to the same
/// scene read now: no `sources` or `sinks`, an obstacle's `boundary` "lattice", no
/// `kernel.type` but "mueller2003", no `fluid.densityEquation` but "summation".
void dropImplicitDefaults(nlohmann::json& j) {
    // Erases object[key] where it holds @a value.
    auto dropIf = [](nlohmann::json& object, const char* key, const char* value) {
        if (object.is_object() && object.contains(key) && object[key] == value)
            object.erase(key);
    };
    if (j.contains("kernel")) dropIf(j["kernel"], "type", "mueller2003");
    if (j.contains("fluid")) dropIf(j["fluid"], "densityEquation", "summation");
    for (const char* key : {"sources", "sinks"})
        if (j.contains(key) && j[key].is_array() && j[key].empty())
            j.erase(key);
    if (j.contains("obstacles") && j["obstacles"].is_array())
        for (nlohmann::json& o : j["obstacles"]) dropIf(o, "boundary", "lattice");
}

} // namespace

std::string describeSceneChanges(const std::string& before, const std::string& after) {
    nlohmann::json a, b;
    try {
        a = nlohmann::json::parse(before);
        b = nlohmann::json::parse(after);
    } catch (const nlohmann::json::exception&) {
        return before == after ? "" : "(the stored scene cannot be parsed)\n";
    }
    dropImplicitDefaults(a);
    dropImplicitDefaults(b);
    // Scene values are floats: show them with float precision, not as the doubles they became.
    auto shown = [](const nlohmann::json& v) {
        auto one = [](const nlohmann::json& x) {
            if (!x.is_number_float()) return x.dump();
            std::ostringstream s;
            s.precision(7);
            s << x.get<double>();
            return s.str();
        };
        if (!v.is_array()) return one(v);
        std::string text = "[";
        for (std::size_t i = 0; i < v.size(); ++i) text += (i ? ", " : "") + one(v[i]);
        return text + "]";
    };
    std::ostringstream out;
    for (const nlohmann::json& op : nlohmann::json::diff(a, b)) {
        const nlohmann::json::json_pointer ptr(op.at("path").get<std::string>());
        const std::string was = a.contains(ptr) ? shown(a.at(ptr)) : "(absent)";
        const std::string now = b.contains(ptr) ? shown(b.at(ptr)) : "(absent)";
        out << "  " << ptr.to_string() << ": " << was << " -> " << now << "\n";
    }
    return out.str();
}

void writeCheckpoint(const std::string& path, const Checkpoint& c) {
    const SimulationState& s = c.state;
    const std::size_t n = s.x.size();
    if (s.v.size() != n || s.id.size() != n)
        throw CheckpointError(path + ": cannot write restart state: inconsistent particle arrays");
    for (const NamedField& f : s.fields)
        if (f.values.size() != n)
            throw CheckpointError(path + ": cannot write restart state: the field '" + f.name +
                                  "' has " + std::to_string(f.values.size()) + " values for " +
                                  std::to_string(n) + " particles");
    std::vector<unsigned char> out;
    std::uint64_t total =
        kHeaderBytes + c.version.size() + c.sceneJson.size() + n * (3 * 4 + 3 * 4 + 4) + 4 + 8;
    for (const NamedField& f : s.fields) total += 4 + f.name.size() + 4 * n;
    out.reserve(total);
    putBytes(out, kMagic, sizeof kMagic);
    put<std::uint32_t>(out, kCheckpointFormatVersion);
    put<std::uint32_t>(out, 0);
    put<std::uint64_t>(out, total);
    put<std::int32_t>(out, s.frame);
    put<std::uint32_t>(out, static_cast<std::uint32_t>(c.version.size()));
    put<double>(out, s.time);
    put<std::uint64_t>(out, n);
    put<std::uint32_t>(out, static_cast<std::uint32_t>(c.sceneJson.size()));
    put<std::uint32_t>(out, s.nextId);
    putBytes(out, c.version.data(), c.version.size());
    putBytes(out, c.sceneJson.data(), c.sceneJson.size());
    for (const Vec3& x : s.x) putBytes(out, x.data(), 12);
    for (const Vec3& v : s.v) putBytes(out, v.data(), 12);
    putBytes(out, s.id.data(), n * 4);
    put<std::uint32_t>(out, static_cast<std::uint32_t>(s.fields.size()));
    for (const NamedField& f : s.fields) {
        put<std::uint32_t>(out, static_cast<std::uint32_t>(f.name.size()));
        putBytes(out, f.name.data(), f.name.size());
        putBytes(out, f.values.data(), 4 * n);
    }
    put<std::uint64_t>(out, fnv1a(out.data(), out.size()));

    const std::string tmp = path + ".tmp." + std::to_string(long(::getpid()));
    auto fail = [&](const std::string& why) {
        std::remove(tmp.c_str());
        throw CheckpointError(path + ": cannot write restart state: " + why);
    };
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) fail(errnoText("cannot create the temporary file"));
    if (!writeAll(fd, out.data(), out.size())) {
        const std::string why = errnoText("write failed");
        ::close(fd);
        fail(why);
    }
    if (::fsync(fd) != 0) {
        const std::string why = errnoText("fsync failed");
        ::close(fd);
        fail(why);
    }
    if (::close(fd) != 0) fail(errnoText("closing the file failed"));
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
        fail(errnoText("cannot rename the temporary file into place"));
    // Make the rename itself durable (a reboot right after must not lose it).
    const std::string dir = std::filesystem::path(path).parent_path().string();
    const int dfd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd >= 0) {
        ::fsync(dfd);
        ::close(dfd);
    }
}

Checkpoint readCheckpoint(const std::string& path) {
    auto bad = [&](const std::string& why) -> CheckpointError {
        return CheckpointError(path + ": " + why);
    };
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw bad(errnoText("cannot open the restart state"));
    struct stat st {};
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        ::close(fd);
        throw bad("not a regular file");
    }
    const std::uint64_t size = static_cast<std::uint64_t>(st.st_size);
    if (size < kHeaderBytes + 8) {
        ::close(fd);
        throw bad("not a sphvdb restart state (" + std::to_string(size) + " bytes, too short)");
    }
    // Check the header before reading the rest, so a corrupt size cannot make us allocate.
    std::vector<unsigned char> in(kHeaderBytes);
    auto readAt = [&](std::size_t offset, std::size_t n) {
        std::size_t done = 0;
        while (done < n) {
            const ssize_t r = ::pread(fd, in.data() + offset + done, n - done,
                                      static_cast<off_t>(offset + done));
            if (r < 0 && errno == EINTR) continue;
            if (r <= 0) return false;
            done += static_cast<std::size_t>(r);
        }
        return true;
    };
    if (!readAt(0, kHeaderBytes)) {
        ::close(fd);
        throw bad(errnoText("cannot read the restart state"));
    }
    if (std::memcmp(in.data(), kMagic, sizeof kMagic) != 0) {
        ::close(fd);
        throw bad("not a sphvdb restart state (wrong magic bytes)");
    }
    const auto format = get<std::uint32_t>(in, 8);
    if (format < 1 || format > kCheckpointFormatVersion) {
        ::close(fd);
        throw bad("restart state format version " + std::to_string(format) +
                  ", this build reads versions 1 to " + std::to_string(kCheckpointFormatVersion));
    }
    const auto total = get<std::uint64_t>(in, 16);
    if (total != size) {
        ::close(fd);
        throw bad("truncated or extended restart state: the header says " +
                  std::to_string(total) + " bytes, the file has " + std::to_string(size));
    }
    const auto frame = get<std::int32_t>(in, 24);
    const auto versionLength = get<std::uint32_t>(in, 28);
    const auto time = get<double>(in, 32);
    const auto n = get<std::uint64_t>(in, 40);
    const auto sceneLength = get<std::uint32_t>(in, 48);
    const auto nextId = format == 1 ? static_cast<std::uint32_t>(n) : get<std::uint32_t>(in, 52);
    const std::uint64_t expected =
        kHeaderBytes + std::uint64_t(versionLength) + sceneLength + n * 28 + 8;
    // Format 3 appends the fields, whose lengths are checked as they are read.
    if (n > (size / 28) || (format < 3 ? expected != size : expected + 4 > size)) {
        ::close(fd);
        throw bad("corrupt restart state: its lengths do not add up to the file size");
    }
    in.resize(size);
    const bool ok = readAt(kHeaderBytes, size - kHeaderBytes);
    ::close(fd);
    if (!ok) throw bad(errnoText("cannot read the restart state"));
    if (fnv1a(in.data(), size - 8) != get<std::uint64_t>(in, size - 8))
        throw bad("corrupt restart state: checksum mismatch");

    Checkpoint c;
    std::size_t at = kHeaderBytes;
    c.version.assign(reinterpret_cast<const char*>(in.data() + at), versionLength);
    at += versionLength;
    c.sceneJson.assign(reinterpret_cast<const char*>(in.data() + at), sceneLength);
    at += sceneLength;
    SimulationState& s = c.state;
    s.frame = frame;
    s.time = time;
    s.nextId = nextId;
    s.x.resize(n);
    s.v.resize(n);
    s.id.resize(n);
    for (std::size_t i = 0; i < n; ++i, at += 12) std::memcpy(s.x[i].data(), in.data() + at, 12);
    for (std::size_t i = 0; i < n; ++i, at += 12) std::memcpy(s.v[i].data(), in.data() + at, 12);
    std::memcpy(s.id.data(), in.data() + at, n * 4);
    at += n * 4;
    if (format >= 3) {
        const auto fields = get<std::uint32_t>(in, at);
        at += 4;
        const std::size_t end = size - 8;
        for (std::uint32_t k = 0; k < fields; ++k) {
            if (end - at < 4) throw bad("corrupt restart state: its fields overrun the file");
            const auto length = get<std::uint32_t>(in, at);
            at += 4;
            if (length == 0 || length > 256 || end - at < length + 4 * n)
                throw bad("corrupt restart state: field " + std::to_string(k) +
                          " has a bad name length or overruns the file");
            NamedField f;
            f.name.assign(reinterpret_cast<const char*>(in.data() + at), length);
            at += length;
            f.values.resize(n);
            std::memcpy(f.values.data(), in.data() + at, 4 * n);
            at += 4 * n;
            s.fields.push_back(std::move(f));
        }
        if (at != end)
            throw bad("corrupt restart state: its lengths do not add up to the file size");
    }
    if (frame < 0 || !std::isfinite(time) || time < 0.0)
        throw bad("corrupt restart state: frame " + std::to_string(frame) + ", time " +
                  std::to_string(time));
    return c;
}

} // namespace sph
