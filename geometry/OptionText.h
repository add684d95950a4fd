#pragma once
/// @file OptionText.h  Numbers and boxes from command-line text, shared by the tools
/// (sph_render, sph_view, sph_whitewater).

#include "Types.h"

#include <cstddef>
#include <string>
#include <vector>

namespace sph::geometry {

/// "1,2.5,-3" -> {1, 2.5, -3}: between @a minCount and @a maxCount finite numbers separated by
/// commas. @throw GeometryError naming @a option otherwise.
std::vector<float> parseNumbers(const std::string& text, const std::string& option,
                                std::size_t minCount, std::size_t maxCount);

/// The container box: six numbers MINX,MINY,MINZ,MAXX,MAXY,MAXZ, or the path of a scene file
/// (JSON), whose `container.min` and `container.max` are read.
/// @throw GeometryError naming @a option, and the file and the JSON pointer of what is wrong
///        (missing, not three finite numbers, min not below max, not JSON).
Box parseContainer(const std::string& text, const std::string& option);

} // namespace sph::geometry
