#pragma once
/// @file SceneReader.h
/// Reading a scene from a JSON file: parsing, `--set` overrides, validation, and the
/// scene-format document generated from the same parameter table (SceneParams.h).
/// Every problem is reported as a SceneError before anything runs.

#include "Scene.h"

#include <stdexcept>
#include <string>
#include <vector>

namespace sph {

/// A scene that cannot be used: what() is "file: /json/pointer: what is wrong"
/// (or "file: what is wrong" when the problem has no place, "file: line L, column C: ..."
/// for JSON syntax errors). For a bad `--set` override, file() is "--set key.path=value".
class SceneError : public std::runtime_error {
public:
    SceneError(const std::string& file, const std::string& pointer, const std::string& message);

    /// The scene file (as given), or "--set key.path=value" for an override.
    const std::string& file() const { return mFile; }
    /// JSON pointer (RFC 6901) of the offending value, e.g. "/fluid/viscosity"; "" if none.
    const std::string& pointer() const { return mPointer; }
    /// The description alone, without file and pointer.
    const std::string& message() const { return mMessage; }

private:
    std::string mFile, mPointer, mMessage;
};

/// Read, override and validate the scene in @a path. Each override is "key.path=value": a
/// dot path into the JSON (array elements by index, e.g. "fluidBlocks.0.min") and a value
/// parsed as JSON, or taken as a string if it is not JSON ("fluid.viscosityModel=mueller2003").
/// name defaults to the file's stem; sourcePath is @a path.
/// @throw SceneError for any problem with the file, an override or the scene it describes.
Scene readScene(const std::string& path, const std::vector<std::string>& overrides = {});

/// As readScene(), on the JSON text @a text; @a sourceName stands for the file in messages
/// and gives the default name (its stem).
Scene readSceneText(const std::string& text, const std::string& sourceName,
                    const std::vector<std::string>& overrides = {});

/// The scene as JSON text in the scene format (all keys, resolved values; unlimited values
/// and absent optional objects left out). readSceneText() of it gives the same scene.
std::string sceneToJsonText(const Scene& scene);

/// The Markdown of docs/scene-format.md, generated from the parameter table that drives
/// the reader (key, type, default, range, unit, meaning; the checks; an example).
std::string sceneFormatMarkdown();

} // namespace sph
