#include "Scene.h"

#include <geometry/Errors.h>

namespace sph {

geometry::SolidPtr solidOf(const Shape& shape) {
    if (shape.solid)
        return shape.solid;
    switch (shape.kind) {
    case Shape::Kind::Box:
        return std::make_shared<geometry::BoxSolid>(shape.box);
    case Shape::Kind::Sphere:
        return std::make_shared<geometry::SphereSolid>(shape.center, shape.radius);
    case Shape::Kind::Cylinder:
        return std::make_shared<geometry::CylinderSolid>(shape.center, shape.axis, shape.radius,
                                                         shape.height);
    case Shape::Kind::Mesh:
        break;
    }
    throw geometry::GeometryError("the mesh shape '" + shape.file + "' was never read");
}

} // namespace sph
