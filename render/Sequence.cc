#include "Sequence.h"

#include "Errors.h"
#include "Obstacles.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <functional>
#include <limits>

namespace fs = std::filesystem;

namespace sph {
namespace render {

long frameNumber(const std::string& fileName) {
    const std::string stem = fs::path(fileName).stem().string();
    size_t end = stem.size();
    while (end > 0 && !std::isdigit(static_cast<unsigned char>(stem[end - 1])))
        --end;
    if (end == 0)
        return -1;
    size_t begin = end;
    while (begin > 0 && std::isdigit(static_cast<unsigned char>(stem[begin - 1])))
        --begin;
    long value = 0;
    for (size_t i = begin; i < end; ++i) {
        const long digit = stem[i] - '0';
        if (value > (std::numeric_limits<long>::max() - digit) / 10)
            return -1;
        value = value * 10 + digit;
    }
    return value;
}

std::string lowerExtension(const std::string& fileName) {
    std::string ext = fs::path(fileName).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext;
}

FrameFile frameFileOf(const std::string& path) {
    const fs::path p(path);
    return {p.string(), p.stem().string(), frameNumber(p.filename().string())};
}

bool isMeshFile(const std::string& fileName) {
    const std::string ext = lowerExtension(fileName);
    return ext == ".ply" || ext == ".obj" || ext == ".stl" || ext == ".off";
}

std::vector<FrameFile> listFilesIn(const std::string& folder,
                                   const std::function<bool(const std::string&)>& accept) {
    std::vector<FrameFile> frames;
    std::error_code ec;
    fs::directory_iterator it(folder, ec);
    if (ec)
        throw SequenceError(folder, "cannot read the folder: " + ec.message());
    for (; it != fs::directory_iterator(); it.increment(ec)) {
        if (ec)
            throw SequenceError(folder, "cannot read the folder: " + ec.message());
        std::error_code fileEc;
        if (!it->is_regular_file(fileEc))
            continue;
        const std::string name = it->path().filename().string();
        if (accept(name))
            frames.push_back(frameFileOf(it->path().string()));
    }
    std::sort(frames.begin(), frames.end(), [](const FrameFile& a, const FrameFile& b) {
        return a.number != b.number ? a.number < b.number : a.path < b.path;
    });
    return frames;
}

std::vector<FrameFile> listSequence(const std::string& folder) {
    std::error_code ec;
    const fs::file_status status = fs::status(folder, ec);
    if (ec || !fs::exists(status))
        throw SequenceError(folder, "no such folder");
    if (!fs::is_directory(status))
        throw SequenceError(folder, "not a folder");
    // sph_sim's obstacle meshes sit beside its frames: they are drawn with --obstacles, not
    // played as frames of fluid.
    std::vector<FrameFile> frames = listFilesIn(folder, [](const std::string& name) {
        return isMeshFile(name) && !isObstacleMeshName(name);
    });
    if (frames.empty()) {
        const bool obstacles = !listFilesIn(folder, isObstacleMeshName).empty();
        throw SequenceError(folder,
                            std::string("no meshes (.ply, .obj, .stl, .off) in the folder") +
                                (obstacles ? " but obstacle meshes (<stem>_obstacles*.ply: "
                                             "give them with --obstacles)"
                                           : ""));
    }
    return frames;
}

std::string picturePath(const std::string& outputFolder, const FrameFile& frame) {
    return (fs::path(outputFolder) / (frame.stem + ".png")).string();
}

} // namespace render
} // namespace sph
