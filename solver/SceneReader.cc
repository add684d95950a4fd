#include "SceneReader.h"

#include <geometry/Errors.h>
#include <geometry/MeshFile.h>
#include <geometry/MeshSolid.h>

#include "Flow.h"
#include "Sampling.h"
#include "SceneParams.h"
#include "Shapes.h"

#include <geometry/PosedSolid.h>

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace sph {
namespace {

using scene::formatNumber;
using scene::Json;
using scene::Param;
using scene::ParamType;

std::string compose(const std::string& file, const std::string& pointer, const std::string& msg) {
    return pointer.empty() ? file + ": " + msg : file + ": " + pointer + ": " + msg;
}

/// RFC 6901 escaping of one pointer segment.
std::string escapeKey(const std::string& key) {
    std::string out;
    for (char c : key) {
        if (c == '~')
            out += "~0";
        else if (c == '/')
            out += "~1";
        else
            out += c;
    }
    return out;
}

std::string quote(const std::string& s) {
    // Invalid UTF-8 (possible in --set arguments) is shown as U+FFFD, never thrown.
    return Json(s).dump(-1, ' ', false, Json::error_handler_t::replace);
}

std::string quotedList(const std::vector<std::string>& names) {
    std::string out;
    for (const std::string& n : names)
        out += (out.empty() ? "" : ", ") + quote(n);
    return out;
}

std::string typeName(const Json& v) {
    switch (v.type()) {
    case Json::value_t::null:
        return "null";
    case Json::value_t::boolean:
        return "a boolean";
    case Json::value_t::string:
        return "a string";
    case Json::value_t::array:
        return "an array";
    case Json::value_t::object:
        return "an object";
    default:
        return v.is_number() ? "a number" : "an unsupported value";
    }
}

std::string expectedName(ParamType t) {
    switch (t) {
    case ParamType::Object:
        return "an object";
    case ParamType::Array:
        return "an array";
    case ParamType::Number:
        return "a number";
    case ParamType::Integer:
        return "an integer";
    case ParamType::String:
        return "a string";
    case ParamType::Enum:
        return "a name";
    case ParamType::Vec3:
        return "an array of 3 numbers";
    case ParamType::NumberOrVec3:
        return "a number or an array of 3 numbers";
    case ParamType::NumberList:
        return "an array of numbers";
    case ParamType::Vec3List:
        return "an array of [x, y, z] arrays";
    case ParamType::RotationList:
        return "an array of [x, y, z, degrees] arrays";
    case ParamType::EnumList:
        return "an array of names";
    }
    return "a value";
}

std::size_t editDistance(const std::string& a, const std::string& b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j)
        row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diag = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t up = row[j];
            const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                              std::tolower(static_cast<unsigned char>(b[j - 1]));
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (same ? 0 : 1)});
            diag = up;
        }
    }
    return row[b.size()];
}

/// " (did you mean "x"?)" for a near miss, else the list of valid names.
std::string suggestion(const std::string& name, const std::vector<std::string>& valid) {
    std::string best;
    std::size_t bestDist = std::string::npos;
    for (const std::string& v : valid) {
        const std::size_t d = editDistance(name, v);
        if (d < bestDist)
            bestDist = d, best = v;
    }
    if (!best.empty() && bestDist <= std::max<std::size_t>(2, name.size() / 3))
        return " (did you mean " + quote(best) + "?)";
    return " (valid keys: " + quotedList(valid) + ")";
}

bool isPrefixPointer(const std::string& prefix, const std::string& ptr) {
    return ptr == prefix || ptr.rfind(prefix + "/", 0) == 0;
}

const char* kAxes[3] = {"x", "y", "z"};

std::string vecText(const Vec3& v) {
    return "[" + formatNumber(v[0], true) + ", " + formatNumber(v[1], true) + ", " +
           formatNumber(v[2], true) + "]";
}


/// Validates a parsed document against the parameter table and fills a Scene.
class Reader {
public:
    explicit Reader(std::string file) : mFile(std::move(file)) {}

    Scene run(const Json& root) {
        if (!root.is_object())
            fail("", "the scene must be a JSON object, got " + typeName(root));
        walkObject(root, "", "", -1);
        for (std::size_t i = 0; i < mScene.fluidBlocks.size(); ++i)
            buildSolid(mScene.fluidBlocks[i].shape, "/fluidBlocks/" + std::to_string(i));
        for (std::size_t i = 0; i < mScene.obstacles.size(); ++i)
            buildSolid(mScene.obstacles[i], "/obstacles/" + std::to_string(i));
        for (std::size_t i = 0; i < mScene.sinks.size(); ++i)
            buildSolid(mScene.sinks[i].shape, "/sinks/" + std::to_string(i));
        for (std::size_t i = 0; i < mScene.obstacles.size(); ++i)
            checkMotion(mScene.obstacles[i], root.at("obstacles").at(i),
                        "/obstacles/" + std::to_string(i) + "/motion");
        checkScene(root);
        mScene.sourcePath = mFile;
        if (!root.contains("name"))
            mScene.name = std::filesystem::path(mFile).stem().string();
        return mScene;
    }

private:
    [[noreturn]] void fail(const std::string& ptr, const std::string& msg) const {
        throw SceneError(mFile, ptr, msg);
    }

    double checkNumber(const scene::Range& range, const Json& v, const std::string& ptr) const {
        if (!v.is_number())
            fail(ptr, "expected a number, got " + typeName(v));
        const double d = v.get<double>();
        if (!std::isfinite(d))
            fail(ptr, "must be a finite number");
        if (std::fabs(d) > scene::kMaxMagnitude)
            fail(ptr, formatNumber(d) + " is too large (numbers are limited to magnitude " +
                          formatNumber(scene::kMaxMagnitude) + ")");
        const std::string rangeText = range.text();
        const std::string must =
            rangeText[0] == '[' || rangeText[0] == '(' ? "must be in " : "must be ";
        if (!range.contains(d))
            fail(ptr, must + rangeText + ", got " + formatNumber(d));
        if (!range.contains(static_cast<float>(d)))
            fail(ptr, must + rangeText + ", got " + formatNumber(d) + " (" +
                          formatNumber(static_cast<float>(d), true) + " as a 32-bit float)");
        return d;
    }

    void walkValue(const Param& p, const Json& v, const std::string& ptr, int index) {
        switch (p.type) {
        case ParamType::Object:
            if (!v.is_object())
                fail(ptr, "expected an object, got " + typeName(v));
            walkObject(v, p.path, ptr, index);
            break;
        case ParamType::Array:
            if (!v.is_array())
                fail(ptr, "expected an array, got " + typeName(v));
            if (p.nonEmpty && v.empty())
                fail(ptr, "must hold at least one element");
            p.set(mScene, index, v);
            for (std::size_t i = 0; i < v.size(); ++i) {
                const std::string elemPtr = ptr + "/" + std::to_string(i);
                if (!v[i].is_object())
                    fail(elemPtr, "expected an object, got " + typeName(v[i]));
                walkObject(v[i], p.path + "[]", elemPtr, static_cast<int>(i));
            }
            return;
        case ParamType::Number:
            checkNumber(p.range, v, ptr);
            break;
        case ParamType::Integer: {
            if (!v.is_number())
                fail(ptr, "expected an integer, got " + typeName(v));
            const double d = v.get<double>();
            if (std::isfinite(d) && d != std::floor(d))
                fail(ptr, "expected an integer, got " + formatNumber(d));
            checkNumber(p.range, v, ptr);
            break;
        }
        case ParamType::String:
            if (!v.is_string())
                fail(ptr, "expected a string, got " + typeName(v));
            break;
        case ParamType::Enum: {
            if (!v.is_string())
                fail(ptr,
                     "expected a name (one of " + quotedList(p.choices) + "), got " + typeName(v));
            const std::string name = v.get<std::string>();
            if (std::find(p.choices.begin(), p.choices.end(), name) == p.choices.end())
                fail(ptr, "unknown " + p.key() + " " + quote(name) +
                              "; valid: " + quotedList(p.choices));
            break;
        }
        case ParamType::NumberList:
        case ParamType::Vec3List:
        case ParamType::RotationList:
            checkList(p, v, ptr);
            break;
        case ParamType::EnumList:
            if (!v.is_array())
                fail(ptr, "expected an array of names (from " + quotedList(p.choices) + "), got " +
                              typeName(v));
            for (std::size_t i = 0; i < v.size(); ++i) {
                const std::string elem = ptr + "/" + std::to_string(i);
                if (!v[i].is_string())
                    fail(elem, "expected a name (one of " + quotedList(p.choices) + "), got " +
                                   typeName(v[i]));
                const std::string name = v[i].get<std::string>();
                if (std::find(p.choices.begin(), p.choices.end(), name) == p.choices.end())
                    fail(elem, "unknown name " + quote(name) + "; valid: " + quotedList(p.choices));
                for (std::size_t k = 0; k < i; ++k)
                    if (v[k] == v[i])
                        fail(elem, quote(name) + " is given twice");
            }
            break;
        case ParamType::NumberOrVec3:
            if (v.is_number()) {
                checkNumber(p.range, v, ptr);
                break;
            }
            if (!v.is_array())
                fail(ptr, "expected a number or an array of 3 numbers, got " + typeName(v));
            [[fallthrough]];
        case ParamType::Vec3:
            if (!v.is_array())
                fail(ptr, "expected an array of 3 numbers, got " + typeName(v));
            if (v.size() != 3)
                fail(ptr, "expected an array of 3 numbers, got " + std::to_string(v.size()) +
                              (v.size() == 1 ? " element" : " elements"));
            for (int k = 0; k < 3; ++k)
                checkNumber(p.range, v[k], ptr + "/" + std::to_string(k));
            break;
        }
        if (p.set)
            p.set(mScene, index, v);
    }

    /// An array of numbers, of [x, y, z] or of [x, y, z, degrees] (the range applies to the
    /// numbers of a NumberList and to the angle of a RotationList).
    void checkList(const Param& p, const Json& v, const std::string& ptr) const {
        if (!v.is_array())
            fail(ptr, "expected " + expectedName(p.type) + ", got " + typeName(v));
        if (p.nonEmpty && v.empty())
            fail(ptr, "must hold at least one element");
        const std::size_t width = p.type == ParamType::Vec3List ? 3 : 4;
        for (std::size_t i = 0; i < v.size(); ++i) {
            const std::string elem = ptr + "/" + std::to_string(i);
            if (p.type == ParamType::NumberList) {
                checkNumber(p.range, v[i], elem);
                continue;
            }
            const std::string what = width == 3 ? "[x, y, z]" : "[x, y, z, degrees]";
            if (!v[i].is_array() || v[i].size() != width)
                fail(elem, "expected " + what + " (" + std::to_string(width) + " numbers), got " +
                               (v[i].is_array() ? std::to_string(v[i].size()) + " elements"
                                                : typeName(v[i])));
            for (std::size_t k = 0; k < width; ++k)
                checkNumber(k == 3 ? p.range : scene::Range{}, v[i][k],
                            elem + "/" + std::to_string(k));
        }
    }

    void walkObject(const Json& j, const std::string& path, const std::string& ptr, int index) {
        const std::vector<const Param*> kids = scene::children(path);
        const Param* disc = nullptr;
        for (const Param* k : kids)
            if (k->discriminator)
                disc = k;
        std::string variant;
        if (disc) {
            const auto it = j.find(disc->key());
            if (it == j.end() && disc->required)
                fail(ptr, "missing required key " + quote(disc->key()) + " (one of " +
                              quotedList(disc->choices) + ")");
            if (it != j.end()) {
                walkValue(*disc, *it, ptr + "/" + disc->key(), index);
                variant = it->get<std::string>();
            } else {
                variant = disc->get(Scene{}, index).get<std::string>(); // its default
            }
        }
        for (auto it = j.begin(); it != j.end(); ++it) {
            const std::string& key = it.key();
            if (disc && key == disc->key())
                continue;
            const std::string keyPtr = ptr + "/" + escapeKey(key);
            const auto found = std::find_if(kids.begin(), kids.end(),
                                            [&](const Param* k) { return k->key() == key; });
            if (found == kids.end()) {
                std::vector<std::string> names;
                for (const Param* k : kids)
                    names.push_back(k->key());
                fail(keyPtr, "unknown key " + quote(key) + suggestion(key, names));
            }
            const Param& child = **found;
            if (!child.appliesTo(variant))
                fail(keyPtr, "key " + quote(key) + " does not apply to " + disc->key() + " " +
                                 quote(variant) + " (only to " + quotedList(child.variants) + ")");
            walkValue(child, it.value(), keyPtr, index);
        }
        for (const Param* k : kids)
            if (k->required && k->appliesTo(variant) && !j.contains(k->key()))
                fail(ptr, "missing required key " + quote(k->key()));
    }

    void checkBox(const Box& b, const std::string& ptr) const {
        for (int a = 0; a < 3; ++a)
            if (!(b.max[a] > b.min[a]))
                fail(ptr + "/max", std::string("must be greater than \"min\" on every axis, but ") +
                                       kAxes[a] + ": max " + formatNumber(b.max[a], true) +
                                       " <= min " + formatNumber(b.min[a], true));
    }

    /// Reads a mesh shape's file (relative to the scene file's folder) and places it.
    geometry::TriangleMesh readMesh(const Shape& s, const std::string& ptr) const {
        namespace fs = std::filesystem;
        fs::path path(s.file);
        if (path.is_relative())
            path = fs::path(mFile).parent_path() / path;
        const std::string where = "the mesh " + quote(s.file) +
                                  (path.string() != s.file ? " (" + path.string() + ")" : "");
        if (s.file.empty())
            fail(ptr + "/file", "must name a mesh file");
        if (!geometry::isMeshFileName(s.file))
            fail(ptr + "/file", quote(s.file) + " is not a mesh file name (.obj, .ply, .stl, .off)");
        geometry::TriangleMesh mesh;
        try {
            mesh = geometry::readMeshFile(path.string());
        } catch (const geometry::MeshFileError& e) {
            fail(ptr + "/file", where + ": " + e.problem());
        }
        if (mesh.triangles.empty())
            fail(ptr + "/file", where + " holds no triangles");
        if (!(geometry::surfaceArea(mesh) > 0.0))
            fail(ptr + "/file", where + " has no area: every triangle is degenerate");
        const MeshTransform& t = s.transform;
        if (t.rotateDegrees != 0.0f && !(t.rotateAxis.norm() > 0.0f))
            fail(ptr + "/transform/rotate/axis", "the rotation axis must not be zero");
        const Eigen::Matrix3f rotation =
            t.rotateDegrees == 0.0f
                ? Eigen::Matrix3f::Identity()
                : Eigen::AngleAxisf(t.rotateDegrees * float(3.14159265358979323846 / 180.0),
                                    t.rotateAxis.normalized())
                      .toRotationMatrix();
        for (Vec3& v : mesh.vertices)
            v = rotation * v.cwiseProduct(t.scale) + t.translate;
        mesh.normals.clear();
        return mesh;
    }

    /// Makes the solid of a fluid block or an obstacle, reading a mesh shape's file.
    void buildSolid(Shape& s, const std::string& ptr) {
        if (s.kind == Shape::Kind::Cylinder)
            normalise(s.axis, ptr + "/axis", "cylinder axis");
        if (s.kind != Shape::Kind::Mesh) {
            s.solid = solidOf(s);
            return;
        }
        const geometry::TriangleMesh mesh = readMesh(s, ptr);
        std::shared_ptr<const geometry::MeshSolid> solid;
        try {
            solid = std::make_shared<const geometry::MeshSolid>(mesh);
        } catch (const geometry::GeometryError& e) {
            fail(ptr + "/file", "the mesh " + quote(s.file) + ": " + e.what());
        }
        const geometry::MeshTopology& topo = solid->topology();
        const std::string head = mFile + ": " + ptr + "/file: the mesh " + quote(s.file);
        if (!topo.closed())
            mScene.warnings.push_back(
                head + " is not closed (" + std::to_string(topo.boundaryEdges) +
                " open and " + std::to_string(topo.nonManifoldEdges) +
                " non-manifold edges); its inside is decided by the winding number");
        if (solid->flippedTriangles() > 0)
            mScene.warnings.push_back(head + ": " + std::to_string(solid->flippedTriangles()) +
                                      " of " + std::to_string(solid->mesh().triangles.size()) +
                                      " triangles faced inwards (an inside-out or mixed mesh); "
                                      "they were turned");
        s.solid = solid;
    }

    /// Checks an obstacle's motion keys that need more than their own values, normalises its
    /// directions and sets the default pivot (@a obstacle: the obstacle's JSON object).
    void checkMotion(Shape& s, const Json& obstacle, const std::string& ptr) const {
        Motion& m = s.motion;
        if (!m.moves())
            return;
        const Json& jm = obstacle.at("motion");
        if (!jm.contains("pivot")) {
            const Box b = solidOf(s)->bounds();
            m.pivot = 0.5f * (b.min + b.max);
        }
        auto unit = [&](Vec3& v, const std::string& key, const std::string& what) {
            normalise(v, ptr + "/" + key, what);
        };
        switch (m.kind) {
        case Motion::Kind::Still:
            return;
        case Motion::Kind::Rotation:
            unit(m.axis, "axis", "rotation axis");
            return;
        case Motion::Kind::Oscillation:
            unit(m.direction, "direction", "oscillation direction");
            return;
        case Motion::Kind::Keyframes:
            break;
        }
        const std::size_t n = m.times.size();
        for (std::size_t k = 1; k < n; ++k)
            if (!(m.times[k] > m.times[k - 1]))
                fail(ptr + "/times/" + std::to_string(k),
                     "key times must increase: " + formatNumber(m.times[k], true) +
                         " follows " + formatNumber(m.times[k - 1], true));
        auto sameCount = [&](std::size_t count, const std::string& key) {
            if (jm.contains(key) && count != n)
                fail(ptr + "/" + key, "holds " + std::to_string(count) +
                                          (count == 1 ? " entry" : " entries") + " for " +
                                          std::to_string(n) + " key times (one per time)");
        };
        sameCount(m.translations.size(), "translations");
        sameCount(m.rotations.size(), "rotations");
        for (std::size_t k = 0; k < m.rotations.size(); ++k)
            if (m.rotations[k][3] != 0.0f && !(m.rotations[k].head<3>().norm() > 1e-12f))
                fail(ptr + "/rotations/" + std::to_string(k),
                     "the rotation axis must not be zero (the angle is " +
                         formatNumber(m.rotations[k][3], true) + " degrees)");
    }

    /// A moving obstacle stays within the container's wall layers and one spacing (the
    /// neighbour grid's domain) at every frame time and key time of the run.
    void checkMotionInside(const Shape& s, const std::string& ptr) const {
        if (!s.motion.moves())
            return;
        const geometry::RigidMotion motion = motionOf(s.motion);
        const Box body = solidOf(s)->bounds();
        const float margin = (boundaryLayers(mScene) + 1) * mScene.particleSpacing;
        const Box allowed = mScene.container.expanded(margin);
        const double end = mScene.time.frames / mScene.time.fps;
        std::vector<double> times;
        for (int f = 0; f <= mScene.time.frames; ++f)
            times.push_back(f / mScene.time.fps);
        for (float t : s.motion.times)
            if (t < end)
                times.push_back(t);
        for (double t : times) {
            const Box b = geometry::posedBounds(body, motion.pose(t));
            for (int a = 0; a < 3; ++a)
                if (b.min[a] < allowed.min[a] || b.max[a] > allowed.max[a])
                    fail(ptr + "/motion",
                         "the motion takes the obstacle outside the container along " +
                             std::string(kAxes[a]) + ": at t = " + formatNumber(t) +
                             " s its bounds span " + vecText(b.min) + " to " + vecText(b.max) +
                             ", and a moving obstacle may reach at most " +
                             formatNumber(margin, true) + " m beyond the container " +
                             vecText(mScene.container.min) + " to " +
                             vecText(mScene.container.max));
        }
    }

    void checkInside(const Shape& s, const std::string& ptr, const std::string& what) const {
        const Box b = solidAt(s, 0.0)->bounds();
        const Box& c = mScene.container;
        const float eps = 1e-6f * (c.max - c.min).maxCoeff();
        for (int a = 0; a < 3; ++a)
            if (b.min[a] < c.min[a] - eps || b.max[a] > c.max[a] + eps)
                fail(ptr, "the " + what + " reaches outside the container along " + kAxes[a] +
                              (s.motion.moves() ? " where its motion starts it (t = 0)" : "") +
                              ": it spans " + vecText(b.min) + " to " + vecText(b.max) +
                              ", the container " + vecText(c.min) + " to " + vecText(c.max));
    }

    void checkScene(const Json& root) {
        // Keep in step with scene::sceneChecks(), which documents these in this order.
        if (root.contains("name") && mScene.name.empty())
            fail("/name", "must not be empty");
        std::string spacingPtr = "/particles/spacing";
        if (root.contains("particles")) {
            const Json& p = root["particles"];
            const bool hasSpacing = p.contains("spacing"), hasRadius = p.contains("radius");
            if (hasSpacing && hasRadius)
                fail("/particles", "give either \"spacing\" or \"radius\", not both");
            if (!hasSpacing && !hasRadius)
                fail("/particles", "give one of \"spacing\" and \"radius\"");
            if (hasRadius)
                spacingPtr = "/particles/radius";
        }

        checkBox(mScene.container, "/container");
        for (std::size_t i = 0; i < mScene.fluidBlocks.size(); ++i)
            if (mScene.fluidBlocks[i].shape.kind == Shape::Kind::Box)
                checkBox(mScene.fluidBlocks[i].shape.box, "/fluidBlocks/" + std::to_string(i));
        for (std::size_t i = 0; i < mScene.obstacles.size(); ++i)
            if (mScene.obstacles[i].kind == Shape::Kind::Box)
                checkBox(mScene.obstacles[i].box, "/obstacles/" + std::to_string(i));
        for (std::size_t i = 0; i < mScene.sinks.size(); ++i)
            if (mScene.sinks[i].shape.kind == Shape::Kind::Box)
                checkBox(mScene.sinks[i].shape.box, "/sinks/" + std::to_string(i));
        for (std::size_t i = 0; i < mScene.forces.size(); ++i)
            if (mScene.forces[i].hasRegion)
                checkBox(mScene.forces[i].region, "/forces/" + std::to_string(i) + "/region");

        const float d = mScene.particleSpacing;
        const Vec3 extent = mScene.container.max - mScene.container.min;
        for (int a = 0; a < 3; ++a) {
            if (d > extent[a])
                fail(spacingPtr, "the particle spacing " + formatNumber(d, true) +
                                     " is larger than the container along " + kAxes[a] + " (" +
                                     formatNumber(extent[a], true) + ")");
            if (extent[a] / d > scene::kMaxCellsPerAxis)
                fail(spacingPtr, "the container spans " + formatNumber(std::round(extent[a] / d)) +
                                     " spacings along " + kAxes[a] + "; at most " +
                                     formatNumber(scene::kMaxCellsPerAxis) + " are supported");
        }

        for (std::size_t i = 0; i < mScene.fluidBlocks.size(); ++i)
            checkInside(mScene.fluidBlocks[i].shape, "/fluidBlocks/" + std::to_string(i),
                        "fluid block");
        for (std::size_t i = 0; i < mScene.obstacles.size(); ++i)
            checkInside(mScene.obstacles[i], "/obstacles/" + std::to_string(i), "obstacle");
        for (std::size_t i = 0; i < mScene.obstacles.size(); ++i)
            checkMotionInside(mScene.obstacles[i], "/obstacles/" + std::to_string(i));

        for (std::size_t i = 0; i < mScene.forces.size(); ++i) {
            ForceField& f = mScene.forces[i];
            const std::string ptr = "/forces/" + std::to_string(i);
            const Json& jf = root["forces"][i];
            checkWindow(f.startTime, f.endTime, jf, ptr);
            if (f.kind == ForceField::Kind::Vortex)
                normalise(f.axis, ptr + "/axis", "vortex axis");
        }

        if (mScene.pressure.solver == PressureSolverKind::Dfsph && root.contains("fluid")) {
            const Json& fluid = root["fluid"];
            if (mScene.fluid.densityEquation == DensityEquation::Continuity)
                fail("/fluid/densityEquation",
                     "\"continuity\" is a density of the weakly compressible solver; "
                     "pressure.solver \"dfsph\" sums the density");
            for (const char* key : {"artificialViscosity", "taitGamma", "negativePressure",
                                    "negativePressureScale"})
                if (fluid.contains(key))
                    mScene.warnings.push_back(mFile + ": /fluid/" + key +
                                              ": has no effect with pressure.solver \"dfsph\" "
                                              "(a setting of the weakly compressible solver)");
        }
        if (mScene.pressure.minIterations > mScene.pressure.maxIterations)
            fail("/pressure/minIterations",
                 "must be at most pressure.maxIterations (" +
                     std::to_string(mScene.pressure.maxIterations) + "), got " +
                     std::to_string(mScene.pressure.minIterations));

        if (mScene.fluidBlocks.empty() && mScene.sources.empty())
            fail(root.contains("fluidBlocks") ? "/fluidBlocks" : "",
                 root.contains("fluidBlocks")
                     ? "must hold at least one element when the scene has no \"sources\""
                     : "missing required key \"fluidBlocks\" (or \"sources\" to emit the fluid)");
        for (std::size_t i = 0; i < mScene.sources.size(); ++i)
            checkSource(mScene.sources[i], root["sources"][i], "/sources/" + std::to_string(i));
        for (std::size_t i = 0; i < mScene.sinks.size(); ++i)
            checkSink(mScene.sinks[i], root["sinks"][i], "/sinks/" + std::to_string(i));

        checkMemory();

        for (std::size_t i = 0; i < mScene.fluidBlocks.size(); ++i) {
            Scene one = mScene;
            one.fluidBlocks = {mScene.fluidBlocks[i]};
            // Sampling is exact but costs time; a block of more than 2M lattice cells that
            // passed the checks above holds particles unless obstacles cover all of it.
            if (estimateFluidParticles(one) <= 2e6 && sampleFluid(one).empty())
                fail("/fluidBlocks/" + std::to_string(i),
                     "the fluid block holds no particles (it is thinner than the spacing " +
                         formatNumber(d, true) + " or lies inside obstacles)");
        }
    }

    /// Makes @a v unit length, refusing a zero one ("the <what> must not be zero" at @a ptr).
    /// A vector already unit length within float rounding stays as it is, so that a scene
    /// written out and read back is the same scene.
    void normalise(Vec3& v, const std::string& ptr, const std::string& what) const {
        const float n = v.norm();
        if (!(n > 1e-12f))
            fail(ptr, "the " + what + " must not be zero");
        if (std::abs(n - 1.0f) > 4e-7f)
            v /= n;
    }

    /// A time window: `end` (at @a ptr, or `start` when the scene gives no end) after `start`.
    void checkWindow(float start, float end, const Json& j, const std::string& ptr) const {
        if (!(start < end))
            fail(ptr + (j.contains("end") ? "/end" : "/start"),
                 "\"end\" (" + formatNumber(end, true) + ") must be greater than \"start\" (" +
                     formatNumber(start, true) + ")");
    }

    void checkSource(Source& s, const Json& j, const std::string& ptr) {
        const bool hasSpeed = j.contains("speed"), hasRate = j.contains("flowRate");
        if (hasSpeed == hasRate)
            fail(ptr, hasSpeed ? "give either \"speed\" or \"flowRate\", not both"
                               : "give one of \"speed\" and \"flowRate\"");
        checkWindow(s.startTime, s.endTime, j, ptr);
        normalise(s.direction, ptr + "/direction", "direction");
        if (s.kind == Source::Kind::Rectangle && j.contains("widthDirection")) {
            const Vec3 w = s.widthDirection - s.direction * s.direction.dot(s.widthDirection);
            if (!(w.norm() > 1e-3f * s.widthDirection.norm()))
                fail(ptr + "/widthDirection",
                     s.widthDirection.norm() > 0.0f
                         ? "the width direction must not be along \"direction\""
                         : "the width direction must not be zero");
        }
        const float d = mScene.particleSpacing;
        const Box& c = mScene.container;
        const float half = 0.499f * d; // as the initial fluid (Sampling.cc)
        for (const Vec3& p : nozzlePoints(s, d)) {
            if ((p.array() <= c.min.array()).any() || (p.array() >= c.max.array()).any())
                fail(ptr, "the nozzle reaches outside the container: its lattice point " +
                              vecText(p) + " is not inside " + vecText(c.min) + " to " +
                              vecText(c.max));
            for (int a = 0; a < 3; ++a)
                if ((!mScene.open(a, false) && p[a] - c.min[a] < half) ||
                    (!mScene.open(a, true) && c.max[a] - p[a] < half))
                    fail(ptr, "the nozzle's lattice point " + vecText(p) +
                                  " is closer than half a spacing (" + formatNumber(0.5f * d, true) +
                                  " m) to the container's wall at " + kAxes[a] + " = " +
                                  formatNumber(p[a] - c.min[a] < half ? c.min[a] : c.max[a], true) +
                                  "; fluid would start against the wall");
        }
        const double speed = emissionSpeed(s, d);
        const float cs = mScene.fluid.speedOfSound;
        const std::string key = ptr + (hasSpeed ? "/speed" : "/flowRate");
        const std::string what =
            hasSpeed ? "the speed " + formatNumber(speed, true) + " m/s"
                     : "the flow rate gives the speed " + formatNumber(float(speed), true) +
                           " m/s (over " + std::to_string(nozzlePoints(s, d).size()) +
                           " lattice points of " + formatNumber(d, true) + " m)";
        const std::string is = hasSpeed ? " is" : ", which is";
        if (!(speed < cs))
            fail(key, what + is + " not below fluid.speedOfSound (" + formatNumber(cs, true) +
                          " m/s): the weakly compressible model needs c_s about 10 times the "
                          "fastest flow");
        if (speed > 0.1 * cs)
            mScene.warnings.push_back(mFile + ": " + key + ": " + what + is +
                                      " more than a tenth of fluid.speedOfSound (" +
                                      formatNumber(cs, true) +
                                      " m/s); density errors grow past about 1%");
    }

    void checkSink(const Sink& s, const Json& j, const std::string& ptr) const {
        checkWindow(s.startTime, s.endTime, j, ptr);
        const Box b = solidOf(s.shape)->bounds();
        const Box& c = mScene.container;
        for (int a = 0; a < 3; ++a)
            if (b.max[a] <= c.min[a] || b.min[a] >= c.max[a])
                fail(ptr, "the sink lies outside the container along " + std::string(kAxes[a]) +
                              ": it spans " + vecText(b.min) + " to " + vecText(b.max) +
                              ", the container " + vecText(c.min) + " to " + vecText(c.max));
    }

    void checkMemory() const {
        const double fluid = estimateFluidParticles(mScene) +
                             estimateEmittedParticles(mScene, mScene.time.frames / mScene.time.fps);
        const double boundary = estimateBoundaryParticles(mScene);
        const double ratio = double(mScene.particleSpacing) / mScene.voxelSize();
        const double voxels = fluid * ratio * ratio * ratio;
        const double bytes =
            (fluid + boundary) * scene::kBytesPerParticle + voxels * scene::kBytesPerVoxel;
        const long pages = sysconf(_SC_PHYS_PAGES), pageSize = sysconf(_SC_PAGESIZE);
        if (pages <= 0 || pageSize <= 0)
            return; // unknown: nothing to compare with
        const double available = double(pages) * double(pageSize);
        if (bytes > available) {
            char buf[320];
            std::snprintf(buf, sizeof buf,
                          "the scene needs about %.3g GB of memory (%.3g fluid and %.3g boundary "
                          "particles, %.3g voxels), more than the %.3g GB this machine has",
                          bytes / 1e9, fluid, boundary, voxels, available / 1e9);
            fail("", buf);
        }
    }

    std::string mFile;
    Scene mScene;
};

/// Where an override was applied (or created an object), for blaming errors on it.
struct Applied {
    std::string pointer;
    std::string text;
};

/// The value a key has when absent (from a Scene with one default element per array).
Json defaultValue(const Param& p) {
    static const Scene docScene = [] {
        Scene s;
        s.fluidBlocks.resize(1);
        s.obstacles.resize(1);
        s.forces.resize(1);
        s.sources.resize(1);
        s.sinks.resize(1);
        return s;
    }();
    return p.get ? p.get(docScene, 0) : Json();
}

bool isIndex(const std::string& s) {
    return !s.empty() && s.size() <= 9 &&
           std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

void applyOverride(Json& root, const std::string& text, std::vector<Applied>& applied) {
    const std::string src = "--set " + text;
    const auto eq = text.find('=');
    if (eq == std::string::npos || eq == 0)
        throw SceneError(src, "", "expected key.path=value");
    const std::string keyPath = text.substr(0, eq), valueText = text.substr(eq + 1);
    Json value;
    try {
        value = Json::parse(valueText);
    } catch (const nlohmann::json::exception&) {
        value = valueText;
    }

    std::vector<std::string> segs;
    std::stringstream ss(keyPath);
    for (std::string seg; std::getline(ss, seg, '.');)
        segs.push_back(seg);
    if (keyPath.back() == '.')
        segs.push_back("");

    Json* node = &root;
    Json* parent = nullptr;
    std::string schema, ptr;
    ParamType kind = ParamType::Object;
    const Param* cur = nullptr;
    for (const std::string& seg : segs) {
        if (seg.empty())
            throw SceneError(src, ptr, "empty key in the path");
        if (kind == ParamType::Object) {
            const std::vector<const Param*> kids = scene::children(schema);
            const auto found = std::find_if(kids.begin(), kids.end(),
                                            [&](const Param* k) { return k->key() == seg; });
            if (found == kids.end()) {
                std::vector<std::string> names;
                for (const Param* k : kids)
                    names.push_back(k->key());
                throw SceneError(src, ptr + "/" + escapeKey(seg),
                                 "unknown key " + quote(seg) + suggestion(seg, names));
            }
            if (node->is_null())
                *node = Json::object();
            if (!node->is_object())
                throw SceneError(src, ptr, "cannot set a key inside " + typeName(*node));
            ptr += "/" + escapeKey(seg);
            if (!node->contains(seg))
                applied.push_back({ptr, text});
            parent = node;
            node = &(*node)[seg];
            cur = *found;
            schema = cur->path;
            kind = cur->type;
        } else if (kind == ParamType::Array || kind == ParamType::Vec3) {
            if (!isIndex(seg))
                throw SceneError(src, ptr + "/" + escapeKey(seg),
                                 "expected an array index, got " + quote(seg));
            if (node->is_null() && kind == ParamType::Array)
                *node = Json::array();
            if (node->is_null() && kind == ParamType::Vec3)
                *node = defaultValue(*cur);
            if (!node->is_array())
                throw SceneError(src, ptr, "cannot index into " + typeName(*node));
            const std::size_t i = std::stoul(seg), n = node->size();
            if (i > n || (kind == ParamType::Vec3 && i >= n))
                throw SceneError(src, ptr + "/" + seg,
                                 "index " + seg + " is past the end of the array (" +
                                     std::to_string(n) + " elements)");
            ptr += "/" + seg;
            if (i == n) {
                node->push_back(Json());
                applied.push_back({ptr, text});
            }
            parent = nullptr;
            node = &(*node)[i];
            if (kind == ParamType::Array) {
                schema += "[]";
                kind = ParamType::Object;
            } else {
                kind = ParamType::Number;
                cur = nullptr;
            }
        } else {
            throw SceneError(src, ptr,
                             "is " + expectedName(kind) + ", it has no key " + quote(seg));
        }
    }
    *node = value;
    applied.push_back({ptr, text});

    // Switching between alternatives replaces the file's choice: the other of
    // spacing/radius, and keys that do not apply to a new shape/type/model.
    if (cur && parent) {
        if (cur->path == "particles.spacing")
            parent->erase("radius");
        if (cur->path == "particles.radius")
            parent->erase("spacing");
        if (cur->path == "sources[].speed")
            parent->erase("flowRate");
        if (cur->path == "sources[].flowRate")
            parent->erase("speed");
        if (cur->discriminator && value.is_string())
            for (const Param* k : scene::children(cur->parent()))
                if (!k->appliesTo(value.get<std::string>()))
                    parent->erase(k->key());
    }
}

/// Line and column (1-based) of the 1-based byte position @a byte in @a text.
std::pair<std::size_t, std::size_t> lineColumn(const std::string& text, std::size_t byte) {
    const std::size_t end = std::min(text.size(), byte > 0 ? byte - 1 : 0);
    std::size_t line = 1, lineStart = 0;
    for (std::size_t i = 0; i < end; ++i)
        if (text[i] == '\n')
            ++line, lineStart = i + 1;
    return {line, end - lineStart + 1};
}

/// Parser callback state that refuses duplicate keys (the JSON library would keep the last
/// one silently), naming the duplicate by its JSON pointer.
class DuplicateKeyCheck {
public:
    explicit DuplicateKeyCheck(const std::string& file) : mFile(file) {}

    bool operator()(int, nlohmann::json::parse_event_t event, Json& parsed) {
        using E = nlohmann::json::parse_event_t;
        switch (event) {
        case E::object_start:
            mFrames.push_back({false, 0, {}, {}});
            break;
        case E::array_start:
            mFrames.push_back({true, 0, {}, {}});
            break;
        case E::object_end:
        case E::array_end:
            mFrames.pop_back();
            elementDone();
            break;
        case E::key: {
            Frame& top = mFrames.back();
            top.key = parsed.get<std::string>();
            if (!top.keys.insert(top.key).second)
                throw SceneError(mFile, pointer(), "duplicate key " + quote(top.key));
            break;
        }
        case E::value:
            elementDone();
            break;
        }
        return true;
    }

private:
    struct Frame {
        bool array;
        std::size_t index;
        std::string key;
        std::set<std::string> keys;
    };

    void elementDone() {
        if (!mFrames.empty() && mFrames.back().array)
            ++mFrames.back().index;
    }

    std::string pointer() const {
        std::string ptr;
        for (const Frame& f : mFrames)
            ptr += "/" + (f.array ? std::to_string(f.index) : escapeKey(f.key));
        return ptr;
    }

    std::string mFile;
    std::vector<Frame> mFrames;
};

Json parseText(const std::string& text, const std::string& file) {
    try {
        return Json::parse(text, DuplicateKeyCheck(file), /*allow_exceptions=*/true,
                           /*ignore_comments=*/true);
    } catch (const nlohmann::json::parse_error& e) {
        const auto [line, column] = lineColumn(text, e.byte);
        std::string what = e.what();
        const auto col = what.find("column ");
        const auto colon = col == std::string::npos ? col : what.find(": ", col);
        if (colon != std::string::npos)
            what = what.substr(colon + 2);
        throw SceneError(file, "",
                         "line " + std::to_string(line) + ", column " + std::to_string(column) +
                             ": not valid JSON: " + what);
    } catch (const nlohmann::json::out_of_range& e) {
        // "number overflow parsing '1e999'": find the number to say where it is.
        std::string what = e.what();
        const auto q1 = what.find('\''), q2 = what.rfind('\'');
        std::string where;
        if (q1 != std::string::npos && q2 > q1) {
            const auto at = text.find(what.substr(q1 + 1, q2 - q1 - 1));
            if (at != std::string::npos) {
                const auto [line, column] = lineColumn(text, at + 1);
                where =
                    "line " + std::to_string(line) + ", column " + std::to_string(column) + ": ";
            }
            what = "number out of range: " + what.substr(q1 + 1, q2 - q1 - 1);
        }
        throw SceneError(file, "", where + what);
    }
}

} // namespace

SceneError::SceneError(const std::string& file, const std::string& pointer,
                       const std::string& message)
    : std::runtime_error(compose(file, pointer, message)), mFile(file), mPointer(pointer),
      mMessage(message) {}

Scene readSceneText(const std::string& text, const std::string& sourceName,
                    const std::vector<std::string>& overrides) {
    Json root = parseText(text, sourceName);
    if (!root.is_object())
        throw SceneError(sourceName, "", "the scene must be a JSON object, got " + typeName(root));
    std::vector<Applied> applied;
    for (const std::string& o : overrides)
        applyOverride(root, o, applied);
    try {
        return Reader(sourceName).run(root);
    } catch (const SceneError& e) {
        for (auto it = applied.rbegin(); it != applied.rend(); ++it)
            if (isPrefixPointer(it->pointer, e.pointer()))
                throw SceneError("--set " + it->text, e.pointer(), e.message());
        throw;
    }
}

Scene readScene(const std::string& path, const std::vector<std::string>& overrides) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        throw SceneError(path, "", "is a directory, not a scene file");
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw SceneError(path, "", std::string("cannot open: ") + std::strerror(errno));
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad())
        throw SceneError(path, "", "cannot read the file");
    return readSceneText(text.str(), path, overrides);
}

} // namespace sph
