#pragma once
/// @file SolidFwd.h  The solid handle without the solid: what plain-data headers (a scene)
/// need to hold one, so that they do not pull in the geometry classes.

#include <memory>

namespace sph::geometry {

class Solid;
using SolidPtr = std::shared_ptr<const Solid>;

} // namespace sph::geometry
