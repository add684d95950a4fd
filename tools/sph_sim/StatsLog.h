#pragma once
/// @file StatsLog.h
/// Per-frame statistics as JSON lines (<stem>.stats.jsonl), rewritten atomically after
/// every frame so the file on disk is always whole.

#include "solver/Simulation.h"

#include <string>
#include <vector>

namespace sph::tools {

class StatsLog {
public:
    explicit StatsLog(std::string path) : mPath(std::move(path)) {}
    /// Continues an existing file: keeps its lines of frames 1 .. @a lastFrame (in order) and
    /// drops the rest, which the resumed run writes again.
    /// @throw std::runtime_error naming the file when it exists but cannot be read.
    StatsLog(std::string path, int lastFrame);
    /// Appends one frame and rewrites the file (temporary + rename).
    /// @throw std::runtime_error naming the file when it cannot be written.
    void append(const FrameStats& s, std::size_t particles, std::uint64_t activeVoxels);

private:
    std::string mPath;
    std::vector<std::string> mLines;
};

} // namespace sph::tools
