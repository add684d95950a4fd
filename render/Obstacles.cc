#include "Obstacles.h"

#include "Errors.h"

#include <cctype>
#include <cstdio>
#include <filesystem>

namespace fs = std::filesystem;

namespace sph {
namespace render {

namespace {

const std::string kMarker = "_obstacles";

/// The length of the run of digits that ends @a text.
size_t trailingDigits(const std::string& text) {
    size_t n = 0;
    while (n < text.size() && std::isdigit(static_cast<unsigned char>(text[text.size() - 1 - n])))
        ++n;
    return n;
}

/// A file name's parts if it is an obstacle mesh's: "dam_obstacles_0007.ply" -> scene "dam",
/// digits "0007"; "dam_obstacles.ply" -> scene "dam", no digits.
bool splitObstacleName(const std::string& fileName, std::string& scene, std::string& digits) {
    if (!isMeshFile(fileName))
        return false;
    const std::string stem = fs::path(fileName).stem().string();
    const size_t n = trailingDigits(stem);
    std::string head = stem;
    digits.clear();
    if (n > 0 && n < stem.size() && stem[stem.size() - n - 1] == '_') {
        head = stem.substr(0, stem.size() - n - 1);
        digits = stem.substr(stem.size() - n);
    }
    if (head.size() <= kMarker.size() ||
        head.compare(head.size() - kMarker.size(), kMarker.size(), kMarker) != 0)
        return false;
    scene = head.substr(0, head.size() - kMarker.size());
    return true;
}

/// The scene of a fluid frame's stem: its name without the frame number and the separator
/// before it ("dam_0007" -> "dam", "wave-12" -> "wave").
std::string sceneOf(const std::string& stem) {
    std::string head = stem.substr(0, stem.size() - trailingDigits(stem));
    while (!head.empty() && (head.back() == '_' || head.back() == '-' || head.back() == '.'))
        head.pop_back();
    return head;
}

} // namespace

bool isObstacleMeshName(const std::string& fileName) {
    std::string scene, digits;
    return splitObstacleName(fs::path(fileName).filename().string(), scene, digits);
}

ObstacleFiles ObstacleFiles::resolve(const std::vector<std::string>& paths) {
    ObstacleFiles files;
    if (paths.empty())
        return files;
    std::error_code ec;
    if (paths.size() == 1) {
        const std::string& path = paths[0];
        const fs::file_status status = fs::status(path, ec);
        if (ec || !fs::exists(status))
            throw SequenceError(path, "no such obstacle mesh or folder");
        if (fs::is_regular_file(status)) {
            if (!isMeshFile(path))
                throw SequenceError(path, "not a mesh file (.ply, .obj, .stl, .off)");
            files.mSingle = path;
            return files;
        }
        if (!fs::is_directory(status))
            throw SequenceError(path, "neither a mesh file nor a folder");
        files.mFolder = path;
        for (const FrameFile& f : listFilesIn(path, isObstacleMeshName)) {
            std::string scene, digits;
            splitObstacleName(fs::path(f.path).filename().string(), scene, digits);
            Scene& s = files.mScenes[scene];
            if (digits.empty()) {
                s.still = f.path;
            } else if (s.numbered.emplace(f.number, f.path).second && s.numbered.size() == 1) {
                s.digits = digits.size();
                s.extension = fs::path(f.path).extension().string();
            }
        }
        if (files.mScenes.empty())
            throw SequenceError(path, "no obstacle meshes (<stem>_obstacles.ply or "
                                      "<stem>_obstacles_NNNN.ply) in the folder");
        return files;
    }
    files.mFolder = fs::path(paths[0]).parent_path().string();
    for (const std::string& path : paths) {
        const fs::file_status status = fs::status(path, ec);
        if (ec || !fs::exists(status))
            throw SequenceError(path, "no such obstacle mesh");
        if (!fs::is_regular_file(status))
            throw SequenceError(path, "not a file (give one folder, or files)");
        if (!isMeshFile(path))
            throw SequenceError(path, "not a mesh file (.ply, .obj, .stl, .off)");
        const FrameFile f = frameFileOf(path);
        if (f.number < 0)
            throw SequenceError(path, "no frame number in the name (a list of obstacle meshes "
                                      "has one a frame, e.g. dam_obstacles_0007.ply)");
        std::string scene, digits;
        if (!splitObstacleName(fs::path(path).filename().string(), scene, digits) ||
            digits.empty()) {
            scene = sceneOf(f.stem);
            digits = f.stem.substr(f.stem.size() - trailingDigits(f.stem));
        }
        Scene& s = files.mScenes[scene];
        const auto [it, added] = s.numbered.emplace(f.number, path);
        if (!added)
            throw SequenceError(path, "a second obstacle mesh for frame " +
                                          std::to_string(f.number) + " (" + it->second + ")");
        if (s.numbered.size() == 1) {
            s.digits = digits.size();
            s.extension = fs::path(path).extension().string();
        }
    }
    return files;
}

std::string ObstacleFiles::expectedPath(const std::string& stem, const Scene* scene,
                                        long number) const {
    bool numbered = number >= 0;
    if (scene && scene->numbered.empty())
        numbered = false;
    std::string name = stem + kMarker;
    if (numbered) {
        std::string digits = std::to_string(number);
        const size_t width = scene ? scene->digits : mScenes.begin()->second.digits;
        if (digits.size() < width)
            digits.insert(0, width - digits.size(), '0');
        name += "_" + digits;
    }
    name += scene ? scene->extension : std::string(".ply");
    return (fs::path(mFolder) / name).string();
}

std::string ObstacleFiles::pathFor(const FrameFile& frame) const {
    if (!mSingle.empty())
        return mSingle;
    if (mScenes.empty())
        throw RenderError("no obstacle meshes were given");
    const std::string stem = sceneOf(frame.stem);
    const Scene* scene = nullptr;
    std::string sceneStem = stem;
    if (mScenes.size() == 1) {
        sceneStem = mScenes.begin()->first;
        scene = &mScenes.begin()->second;
    } else if (const auto it = mScenes.find(stem); it != mScenes.end()) {
        scene = &it->second;
    }
    const std::string which =
        (frame.number >= 0 ? "for frame " + std::to_string(frame.number) + ", "
                           : std::string("for ")) +
        frame.path + ")";
    if (!scene)
        throw MeshError(expectedPath(sceneStem, nullptr, frame.number),
                        "no such obstacle mesh (" + which);
    if (scene->numbered.empty())
        return scene->still;
    if (frame.number < 0)
        throw SequenceError(frame.path, "no frame number in the name to find its obstacle mesh "
                                        "by (" +
                                            scene->numbered.begin()->second + " ...)");
    const auto it = scene->numbered.find(frame.number);
    if (it == scene->numbered.end())
        throw MeshError(expectedPath(sceneStem, scene, frame.number),
                        "no such obstacle mesh (" + which);
    return it->second;
}

Mesh loadObstacleMesh(const std::string& path) {
    Mesh mesh = loadMesh(path);
    if (mesh.triangleCount() == 0)
        throw MeshError(path, "no triangles (an obstacle mesh must have faces)");
    return mesh;
}

} // namespace render
} // namespace sph
