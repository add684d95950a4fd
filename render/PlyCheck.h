#pragma once
/// @file PlyCheck.h  A strict structural check of PLY files before assimp reads them.
///
/// Assimp 5.2's PLY reader loops forever on a header without `end_header` and crashes on a
/// binary body shorter than its header says; sph_view and sph_render must skip such files.

#include <string>

namespace sph {
namespace render {

/// Walks the header and every record of the PLY file @a path (ASCII or binary, either byte
/// order) and checks that the body holds all that the header announces and that every face
/// index names an existing vertex.
/// @throw MeshError naming the file and what is wrong.
void checkPly(const std::string& path);

} // namespace render
} // namespace sph
