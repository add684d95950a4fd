#pragma once
/// @file Frames.h  What sph_view plays: a folder or a list of mesh files and VDB frame files,
/// and how one of them becomes a Mesh. A VDB frame is meshed when it is loaded, with our
/// marching cubes (sph::surfacing), so the solver's output can be watched without running
/// sph_surface first.

#include "render/Mesh.h"
#include "render/Sequence.h"

#include <optional>
#include <string>
#include <vector>

namespace sph {
namespace render {

/// How VDB frames are meshed (as sph_surface does with its defaults).
struct VdbMeshing {
    std::string gridName = "density"; ///< the float grid to mesh
    std::optional<float> isoValue;    ///< unset: 0.5 for a fog density, 0 for a level set
};

/// True for a .vdb file name (case-insensitive).
bool isVdbFile(const std::string& fileName);

/// The frames named by @a inputs. One folder: its meshes (.ply, .obj, .stl, .off) sorted by
/// frame number as listSequence() does, or, when it holds none, its VDB frames (.vdb) sorted
/// the same way. Otherwise files, each a mesh or a VDB frame, in the order given.
/// When a folder holds both meshes and VDB frames, the meshes are played and @a note (if
/// given) says so.
/// @throw SequenceError naming the folder or file that is missing, of an unknown kind, or a
///        folder that holds no frame.
std::vector<FrameFile> listFrames(const std::vector<std::string>& inputs,
                                  std::string* note = nullptr);

/// Loads one frame: a mesh file through loadMesh(); a VDB frame by reading the float grid
/// (sph::surfacing::readFloatGrid) and meshing it with our marching cubes. A frame with no
/// fluid above the iso value gives an empty mesh.
/// @throw MeshError for a mesh file; for a VDB frame, sph::surfacing::FrameReadError when the
///        file is missing, not VDB, truncated or corrupt, and MeshError for a grid that cannot
///        be meshed; every message starts with the file.
Mesh loadFrame(const std::string& path, const VdbMeshing& vdb = {});

} // namespace render
} // namespace sph
