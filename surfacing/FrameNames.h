#pragma once
/// @file FrameNames.h
/// Frame files and their meshes: output names, frame numbers, --frames ranges.

#include "MeshIO.h"

#include <optional>
#include <string>
#include <vector>

namespace sph::surfacing {

/// `frames/dam_0007.vdb` + `meshes` + PLY -> `meshes/dam_0007.ply` (the input's stem).
std::string meshPathFor(const std::string& framePath, const std::string& outDir, MeshFormat format);

/// The frame number in a file name: the last run of digits in its stem
/// (`dam_0007.vdb` -> 7, `frame12_v2.vdb` -> 2); none if the stem has no digit.
std::optional<long> frameNumber(const std::string& framePath);

/// An inclusive range of frame numbers.
struct FrameRange {
    long first = 0;
    long last = 0;
};

/// "A-B" or "A" (non-negative integers, A <= B). @throw SettingsError otherwise.
FrameRange parseFrameRange(const std::string& text);

/// Indices (in argument order) of the frames whose number lies in @a range; a file without a
/// number in its name counts as its 0-based position in @a framePaths.
std::vector<std::size_t> selectFrames(const std::vector<std::string>& framePaths,
                                      const std::optional<FrameRange>& range);

} // namespace sph::surfacing
