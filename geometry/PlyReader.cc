#include "PlyReader.h"

#include "Errors.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <vector>

namespace sph::geometry {

namespace {

enum class Format { Ascii, BinaryLittle, BinaryBig };

struct Property {
    std::string name;
    int size = 0;      // bytes of the value (of each list item for lists)
    int countSize = 0; // bytes of the list count, 0 for a scalar
    bool countSigned = false;
    bool isSigned = false;
    bool isFloat = false;
};

struct Element {
    std::string name;
    uint64_t count = 0;
    std::vector<Property> properties;
};

/// Size in bytes of a PLY scalar type, 0 if unknown; sets @a isFloat / @a isSigned.
int typeSize(const std::string& type, bool& isFloat, bool& isSigned) {
    isFloat = type == "float" || type == "float32" || type == "double" || type == "float64";
    isSigned = type == "char" || type == "int8" || type == "short" || type == "int16" ||
               type == "int" || type == "int32" || isFloat;
    if (type == "char" || type == "int8" || type == "uchar" || type == "uint8")
        return 1;
    if (type == "short" || type == "int16" || type == "ushort" || type == "uint16")
        return 2;
    if (type == "int" || type == "int32" || type == "uint" || type == "uint32" || type == "float" ||
        type == "float32") {
        return 4;
    }
    if (type == "double" || type == "float64")
        return 8;
    return 0;
}

/// Reads values of the body in order, ASCII or binary.
class BodyReader {
public:
    BodyReader(const std::string& data, size_t offset, Format format, const std::string& path)
        : mData(data), mPos(offset), mFormat(format), mPath(path) {}

    /// The next value of @a size bytes (binary) or the next token (ASCII).
    template <typename What> double read(int size, bool isSigned, bool isFloat, const What& what) {
        if (mFormat == Format::Ascii)
            return readToken(what);
        if (mData.size() - mPos < size_t(size)) {
            throw MeshFileError(mPath, "PLY body ends early, in " + what());
        }
        unsigned char bytes[8];
        std::memcpy(bytes, mData.data() + mPos, size_t(size));
        mPos += size_t(size);
        const bool little = mFormat == Format::BinaryLittle;
        uint64_t raw = 0;
        for (int i = 0; i < size; ++i) {
            raw |= uint64_t(bytes[little ? i : size - 1 - i]) << (8 * i);
        }
        if (isFloat) {
            if (size == 4) {
                float f;
                const uint32_t r32 = uint32_t(raw);
                std::memcpy(&f, &r32, 4);
                return f;
            }
            double d;
            std::memcpy(&d, &raw, 8);
            return d;
        }
        if (isSigned && size < 8 && (raw >> (8 * size - 1)) & 1) {
            return double(int64_t(raw) - (int64_t(1) << (8 * size)));
        }
        return double(raw);
    }

    /// Skips @a count values of @a size bytes.
    template <typename What> void skip(uint64_t count, int size, const What& what) {
        if (mFormat == Format::Ascii) {
            for (uint64_t i = 0; i < count; ++i)
                readToken(what);
            return;
        }
        if (count > (mData.size() - mPos) / uint64_t(size)) {
            throw MeshFileError(mPath, "PLY body ends early, in " + what());
        }
        mPos += size_t(count * uint64_t(size));
    }

private:
    template <typename What> double readToken(const What& what) {
        while (mPos < mData.size() && std::isspace(static_cast<unsigned char>(mData[mPos])))
            ++mPos;
        if (mPos >= mData.size())
            throw MeshFileError(mPath, "PLY body ends early, in " + what());
        const char* begin = mData.c_str() + mPos;
        char* end = nullptr;
        const double value = std::strtod(begin, &end);
        if (end == begin || (*end && !std::isspace(static_cast<unsigned char>(*end)))) {
            throw MeshFileError(mPath, "PLY body: not a number in " + what());
        }
        mPos += size_t(end - begin);
        return value;
    }

    const std::string& mData;
    size_t mPos;
    Format mFormat;
    const std::string& mPath;
};

} // namespace

namespace {

/// readPly(), or with @a points the vertices whatever the faces and, into @a kinds (when not
/// null), each vertex's `kind` property (0 without one).
TriangleMesh readPlyFile(const std::string& path, bool points, std::vector<std::uint8_t>* kinds) {
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw MeshFileError(path, "cannot open the file");
    in.seekg(0, std::ios::end);
    const std::streamoff length = in.tellg();
    in.seekg(0, std::ios::beg);
    if (length < 0)
        throw MeshFileError(path, "cannot read the file");
    std::string data(size_t(length), '\0');
    if (!in.read(data.data(), length))
        throw MeshFileError(path, "cannot read the file");

    // Header: lines up to "end_header".
    size_t pos = 0;
    const auto nextLine = [&](std::string& line) {
        if (pos >= data.size())
            return false;
        size_t end = data.find('\n', pos);
        if (end == std::string::npos)
            end = data.size();
        line = data.substr(pos, end - pos);
        if (!line.empty() && line.back() == '\r')
            line.pop_back();
        pos = end + 1;
        return true;
    };
    std::string line;
    if (!nextLine(line) || (line != "ply" && line != "PLY")) {
        throw MeshFileError(path, "not a PLY file (no 'ply' on the first line)");
    }
    Format format = Format::Ascii;
    bool haveFormat = false, ended = false;
    std::vector<Element> elements;
    int lineNumber = 1;
    while (nextLine(line)) {
        ++lineNumber;
        const std::string where = "PLY header line " + std::to_string(lineNumber);
        std::istringstream words(line);
        std::string keyword;
        words >> keyword;
        if (keyword == "end_header") {
            ended = true;
            break;
        }
        if (keyword.empty() || keyword == "comment" || keyword == "obj_info")
            continue;
        if (keyword == "format") {
            std::string name;
            words >> name;
            if (name == "ascii")
                format = Format::Ascii;
            else if (name == "binary_little_endian")
                format = Format::BinaryLittle;
            else if (name == "binary_big_endian")
                format = Format::BinaryBig;
            else
                throw MeshFileError(path, where + ": unknown format '" + name + "'");
            haveFormat = true;
        } else if (keyword == "element") {
            Element element;
            long long count = -1;
            words >> element.name >> count;
            if (!words || count < 0 || count > (1LL << 31)) {
                throw MeshFileError(path, where + ": bad element line '" + line + "'");
            }
            element.count = uint64_t(count);
            elements.push_back(element);
        } else if (keyword == "property") {
            if (elements.empty())
                throw MeshFileError(path, where + ": property before any element");
            Property property;
            std::string type;
            words >> type;
            if (type == "list") {
                std::string countType, itemType;
                words >> countType >> itemType >> property.name;
                bool countFloat = false;
                property.countSize = typeSize(countType, countFloat, property.countSigned);
                property.size = typeSize(itemType, property.isFloat, property.isSigned);
                if (!property.countSize || countFloat || !property.size) {
                    throw MeshFileError(path, where + ": bad list property '" + line + "'");
                }
            } else {
                words >> property.name;
                property.size = typeSize(type, property.isFloat, property.isSigned);
                if (!property.size)
                    throw MeshFileError(path, where + ": unknown type '" + type + "'");
            }
            if (property.name.empty())
                throw MeshFileError(path, where + ": property without a name");
            elements.back().properties.push_back(property);
        } else {
            throw MeshFileError(path, where + ": unknown keyword '" + keyword + "'");
        }
    }
    if (!ended)
        throw MeshFileError(path, "PLY header has no end_header line");
    if (!haveFormat)
        throw MeshFileError(path, "PLY header has no format line");

    uint64_t vertexCount = 0;
    for (const Element& e : elements) {
        if (e.name == "vertex")
            vertexCount = e.count;
    }
    TriangleMesh mesh;
    mesh.vertices.reserve(size_t(std::min<uint64_t>(vertexCount, 1u << 24)));
    bool haveNormals = false;
    BodyReader body(data, pos, format, path);
    for (const Element& e : elements) {
        if (e.properties.empty())
            continue;
        const bool isVertex = e.name == "vertex", isFace = e.name == "face";
        // Where each vertex property goes: 0-2 position, 3-5 normal, 6 kind, -1 nowhere.
        std::vector<int> slot(e.properties.size(), -1);
        if (isVertex) {
            const char* names[7] = {"x", "y", "z", "nx", "ny", "nz", "kind"};
            bool found[7] = {};
            for (size_t k = 0; k < e.properties.size(); ++k) {
                for (int n = 0; n < (kinds ? 7 : 6); ++n) {
                    if (e.properties[k].name == names[n] && !e.properties[k].countSize) {
                        slot[k] = n;
                        found[n] = true;
                    }
                }
            }
            if (!found[0] || !found[1] || !found[2]) {
                throw MeshFileError(path, "PLY vertex element lacks an x, y or z property");
            }
            haveNormals = found[3] && found[4] && found[5];
            if (haveNormals)
                mesh.normals.reserve(mesh.vertices.capacity());
        }
        std::vector<uint32_t> polygon;
        for (uint64_t r = 0; r < e.count; ++r) {
            float values[7] = {0, 0, 0, 0, 0, 0, 0};
            for (size_t k = 0; k < e.properties.size(); ++k) {
                const Property& p = e.properties[k];
                const auto what = [&] { return e.name + " " + std::to_string(r) + " " + p.name; };
                if (!p.countSize) {
                    if (slot[k] >= 0) {
                        values[slot[k]] = float(body.read(p.size, p.isSigned, p.isFloat, what));
                    } else {
                        body.skip(1, p.size, what);
                    }
                    continue;
                }
                const double count = body.read(p.countSize, p.countSigned, false, what);
                if (count < 0 || count != std::floor(count) || count > 1e6) {
                    throw MeshFileError(path, "PLY body: bad list length in " + what());
                }
                const bool indices =
                    isFace && (p.name == "vertex_indices" || p.name == "vertex_index");
                if (!indices) {
                    body.skip(uint64_t(count), p.size, what);
                    continue;
                }
                polygon.clear();
                for (uint64_t j = 0; j < uint64_t(count); ++j) {
                    const double index = body.read(p.size, p.isSigned, p.isFloat, what);
                    if (!(index >= 0 && index < double(vertexCount))) {
                        throw MeshFileError(path, "PLY body: " + what() + " names vertex " +
                                                  std::to_string(int64_t(index)) + " of " +
                                                  std::to_string(vertexCount));
                    }
                    polygon.push_back(uint32_t(index));
                }
                for (size_t j = 1; j + 1 < polygon.size(); ++j) { // fan; points and lines drop
                    mesh.triangles.push_back({polygon[0], polygon[j], polygon[j + 1]});
                }
            }
            if (isVertex) {
                for (int n = 0; n < 3; ++n) {
                    if (!std::isfinite(values[n])) {
                        throw MeshFileError(path,
                                        "vertex " + std::to_string(r) + ": non-finite coordinate");
                    }
                }
                mesh.vertices.emplace_back(values[0], values[1], values[2]);
                if (haveNormals)
                    mesh.normals.emplace_back(values[3], values[4], values[5]);
                if (kinds)
                    kinds->push_back(std::uint8_t(std::clamp(values[6], 0.0f, 255.0f)));
            }
        }
    }
    if (mesh.triangles.empty() && !points)
        return TriangleMesh();
    return mesh;
}

} // namespace

TriangleMesh readPly(const std::string& path) { return readPlyFile(path, false, nullptr); }

PointCloud readPlyPoints(const std::string& path) {
    PointCloud cloud;
    TriangleMesh m = readPlyFile(path, true, &cloud.kinds);
    cloud.positions = std::move(m.vertices);
    return cloud;
}

} // namespace sph::geometry
