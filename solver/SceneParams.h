#pragma once
/// @file SceneParams.h
/// The one description of every scene-file key (path, type, unit, meaning, range, default,
/// how it is stored in Scene). It drives the JSON reader, its error messages, sceneToJsonText()
/// and the generated docs/scene-format.md. Internal to sph::solver.

#include "Scene.h"

#include <nlohmann/json.hpp>

#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace sph {
namespace scene {

using Json = nlohmann::ordered_json;

enum class ParamType {
    Object, Array, Number, Integer, String, Enum, Vec3, NumberOrVec3,
    NumberList,   ///< [a, b, ...], each number in `range`
    Vec3List,     ///< [[x, y, z], ...]
    RotationList, ///< [[x, y, z, degrees], ...]: an axis (any length) and an angle
    EnumList,     ///< ["name", ...], each one of `choices`, none twice
};

/// An allowed interval of numbers; unbounded ends are infinite.
struct Range {
    double lo = -std::numeric_limits<double>::infinity();
    double hi = std::numeric_limits<double>::infinity();
    bool loOpen = false, hiOpen = false;

    bool contains(double v) const;
    /// "> 0", ">= 0", "[1.5, 4]", "(0, 1]", "any"
    std::string text() const;
};

/// One key of the scene format. Paths are dotted, with "[]" for the elements of an array:
/// "fluid.viscosity", "fluidBlocks[].min". `index` in set/get is the element's index in the
/// enclosing array (-1 outside arrays).
struct Param {
    std::string path;
    ParamType type = ParamType::Number;
    std::string unit;
    std::string meaning;
    Range range;                       ///< Number, Integer (each component for Vec3)
    std::vector<std::string> choices;  ///< Enum: the valid names
    bool discriminator = false;        ///< Enum choosing the variant of its object
    std::vector<std::string> variants; ///< discriminator values this key applies to; {} = all
    bool required = false;             ///< required (in the variants it applies to)
    bool nonEmpty = false;             ///< Array: needs at least one element
    std::string defaultText;           ///< shown instead of the value from a default Scene
    std::function<void(Scene&, int index, const Json&)> set; ///< store a validated value
    std::function<Json(const Scene&, int index)> get;        ///< read back (null: leave out)
    std::function<bool(const Scene&, int index)> present;    ///< Object: written back at all?

    /// The last path segment, e.g. "min" for "fluidBlocks[].min".
    std::string key() const;
    /// The enclosing object's path, e.g. "fluidBlocks[]" ("" for top-level keys).
    std::string parent() const;
    bool appliesTo(const std::string& variant) const;
};

/// All keys, in document order (parents before their children).
const std::vector<Param>& params();

/// The keys directly inside the object at @a objectPath ("" for the top level,
/// "fluidBlocks[]" for an element).
std::vector<const Param*> children(const std::string& objectPath);

/// The checks made on the scene as a whole after every key is valid, in the order made
/// (documentation; SceneReader.cc implements them).
const std::vector<std::string>& sceneChecks();

/// A valid example scene (part of the document; a test reads it).
const std::string& exampleScene();

/// Bytes per particle assumed by the memory check.
constexpr double kBytesPerParticle = 200.0;
/// Bytes per active voxel of the density grid assumed by the memory check.
constexpr double kBytesPerVoxel = 8.0;
/// Largest magnitude accepted for any number.
constexpr double kMaxMagnitude = 1e9;
/// Most lattice cells along one container axis (the sampler packs 21 bits per axis).
constexpr double kMaxCellsPerAxis = 1e6;

/// Shortest decimal text that reads back as @a v (as float when @a asFloat).
std::string formatNumber(double v, bool asFloat = false);

} // namespace scene
} // namespace sph
