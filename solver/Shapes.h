#pragma once
/// @file Shapes.h  From a scene's shapes to geometry: solids (Scene.h declares solidOf() and
/// solidAt()) and rigid motions. Internal to sph::solver and its tests.

#include "Scene.h"

#include <geometry/RigidMotion.h>
#include <geometry/Solid.h>

namespace sph {

/// The rigid motion of an obstacle's `motion` keys (still when it does not move).
/// @throw geometry::GeometryError for keys the reader would have refused (times not
///        increasing).
geometry::RigidMotion motionOf(const Motion& motion);

} // namespace sph
