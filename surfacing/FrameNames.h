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

/// The particles of a frame of sph_sim: `DIR/points/<name>` for the frame `DIR/<name>`.
std::string pointsPathFor(const std::string& framePath);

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

/// The frame files that command-line arguments name, in order: a file as it is (a missing one
/// is reported when it is read); a folder as its `.vdb` files; a pattern with `{}` (any
/// number) or `%d` / `%04d` (printf style: exactly four digits) in its file name as the files
/// of its folder that match, ordered by that number (`frames/dam_{}.vdb`,
/// `frames/dam_%04d.vdb`). A folder's files are ordered by frame number, then name.
/// @throw SettingsError naming the argument when a folder holds no `.vdb` file, a pattern
///        matches none, or the pattern's folder cannot be read.
std::vector<std::string> expandFrameArguments(const std::vector<std::string>& arguments);

} // namespace sph::surfacing
