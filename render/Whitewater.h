#pragma once
/// @file Whitewater.h  sph_whitewater's point clouds as sph_render and sph_view draw them
/// (--whitewater DIR): DIR/<frame stem>.ply for each frame.

#include "Mesh.h"
#include "Sequence.h"

#include <cstdint>
#include <string>
#include <vector>

namespace sph {
namespace render {

/// One frame's whitewater, as Renderer::setWhitewater() takes it.
struct WhitewaterCloud {
    std::vector<float> positions; ///< 3 a particle
    std::vector<uint8_t> kinds;   ///< 0 spray, 1 foam, 2 bubble
};

/// The cloud of each of @a frames in @a folder, every one checked to exist.
/// @throw SequenceError when @a folder is not a folder; MeshError naming the first missing
///        cloud and its frame.
std::vector<std::string> whitewaterPaths(const std::string& folder,
                                         const std::vector<FrameFile>& frames);

/// @throw MeshError naming @a path when it cannot be read.
WhitewaterCloud loadWhitewater(const std::string& path);

/// The disc radius: @a option when positive, else 0.6% of the half diagonal of @a scene.
float whitewaterRadius(float option, const Bounds& scene);

} // namespace render
} // namespace sph
