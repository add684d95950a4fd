#pragma once
/// @file Options.h  Parsing of the option values sph_render and sph_view share.

#include "Mesh.h"

#include <Eigen/Core>

#include <string>
#include <utility>
#include <vector>

namespace sph {
namespace render {

/// "1280x720" -> {1280, 720}. @throw RenderError naming @a option unless both are in [1, 16384].
std::pair<int, int> parseSize(const std::string& text, const std::string& option);

/// "1,2.5,-3" -> {1, 2.5, -3}: between @a minCount and @a maxCount finite numbers separated by
/// commas. @throw RenderError naming @a option otherwise.
std::vector<float> parseNumbers(const std::string& text, const std::string& option, size_t minCount,
                                size_t maxCount);

/// Three numbers as a vector. @throw RenderError naming @a option.
Eigen::Vector3f parseVector3(const std::string& text, const std::string& option);

/// The container box: six numbers MINX,MINY,MINZ,MAXX,MAXY,MAXZ, or the path of a scene file
/// (JSON), whose `container.min` and `container.max` are read.
/// @throw RenderError naming @a option, and the file and the JSON pointer of what is wrong
///        (missing, not three finite numbers, min not below max, not JSON).
Bounds parseContainer(const std::string& text, const std::string& option);

} // namespace render
} // namespace sph
