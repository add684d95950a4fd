#pragma once
/// @file Sequence.h  A folder of meshes, one a frame, ordered by the frame number in the names.

#include <functional>
#include <string>
#include <vector>

namespace sph {
namespace render {

/// One mesh file of a sequence.
struct FrameFile {
    std::string path; ///< full path of the mesh file
    std::string stem; ///< file name without extension, e.g. "dam_0007"
    long number = -1; ///< the last run of digits in the stem, -1 if there is none
};

/// The frame number in a file name: the last run of decimal digits in its stem
/// ("dam_0007.ply" -> 7, "a2b_013.obj" -> 13), or -1 if the stem has no digit.
long frameNumber(const std::string& fileName);

/// The extension of a file name in lower case, with its dot ("A.PLY" -> ".ply"; "" if none).
std::string lowerExtension(const std::string& fileName);

/// The FrameFile of a path: the path, its stem and frameNumber() of its name.
FrameFile frameFileOf(const std::string& path);

/// True for the extensions the sequence reader takes as meshes: .ply, .obj, .stl, .off
/// (case-insensitive).
bool isMeshFile(const std::string& fileName);

/// The regular files of @a folder whose names @a accept takes, sorted by frame number, then by
/// path (files without a number first). Sub-folders are ignored; an empty list is no error.
/// @throw SequenceError if @a folder cannot be read.
std::vector<FrameFile> listFilesIn(const std::string& folder,
                                   const std::function<bool(const std::string&)>& accept);

/// Lists the mesh files of @a folder, sorted by frame number, then by name. Files without a
/// number come first. Other files, sub-folders and obstacle meshes (isObstacleMeshName(),
/// Obstacles.h: `<stem>_obstacles.ply`, `<stem>_obstacles_0001.ply` ...) are ignored.
/// @throw SequenceError if @a folder does not exist, is not a folder, cannot be read or holds
///        no mesh file.
std::vector<FrameFile> listSequence(const std::string& folder);

/// The picture for a mesh: @a outputFolder / (mesh stem + ".png"); "dam_0007.ply" ->
/// "renders/dam_0007.png".
std::string picturePath(const std::string& outputFolder, const FrameFile& frame);

} // namespace render
} // namespace sph
