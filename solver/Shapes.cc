#include "Scene.h"
#include "Shapes.h"

#include <geometry/Errors.h>
#include <geometry/PosedSolid.h>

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

geometry::RigidMotion motionOf(const Motion& m) {
    using geometry::RigidMotion;
    switch (m.kind) {
    case Motion::Kind::Still:
        break;
    case Motion::Kind::Keyframes: {
        std::vector<RigidMotion::Key> keys(m.times.size());
        for (std::size_t k = 0; k < keys.size(); ++k) {
            keys[k].time = m.times[k];
            if (k < m.translations.size())
                keys[k].offset = m.translations[k];
            if (k < m.rotations.size()) {
                keys[k].axis = m.rotations[k].head<3>();
                keys[k].degrees = m.rotations[k][3];
            }
        }
        return RigidMotion::keyframes(std::move(keys),
                                      m.interpolation == Motion::Interpolation::Smooth
                                          ? RigidMotion::Interpolation::Smooth
                                          : RigidMotion::Interpolation::Linear,
                                      m.pivot);
    }
    case Motion::Kind::Rotation:
        return RigidMotion::rotation(m.pivot, m.axis, m.degreesPerSecond);
    case Motion::Kind::Oscillation:
        return RigidMotion::oscillation(m.direction, m.amplitude, m.frequency,
                                        m.phaseDegrees * (3.14159265358979323846 / 180.0),
                                        m.rampTime);
    }
    return RigidMotion();
}

geometry::SolidPtr solidAt(const Shape& shape, double t) {
    geometry::SolidPtr body = solidOf(shape);
    if (!shape.motion.moves())
        return body;
    return std::make_shared<geometry::PosedSolid>(std::move(body), motionOf(shape.motion).pose(t));
}

} // namespace sph
