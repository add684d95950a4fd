/// @file Registry.cc
/// The one place that maps the scene's model names to force models.
#include "ExternalForces.h"
#include "SurfaceTension.h"
#include "Viscosity.h"

namespace sph {

std::vector<ForcePtr> makeForces(const Scene& scene) {
    std::vector<ForcePtr> forces;
    forces.push_back(std::make_unique<ExternalForces>(scene.gravity, scene.forces));
    const FluidSettings& fl = scene.fluid;
    switch (fl.viscosityModel) {
    case ViscosityModel::Mueller2003:
        if (fl.viscosity > 0.0f || fl.boundaryViscosity > 0.0f)
            forces.push_back(
                std::make_unique<ViscosityMueller2003>(fl.viscosity, fl.boundaryViscosity));
        break;
    }
    switch (fl.surfaceTensionModel) {
    case SurfaceTensionModel::None: break;
    case SurfaceTensionModel::Akinci2013:
        if (fl.surfaceTension > 0.0f)
            forces.push_back(std::make_unique<SurfaceTensionAkinci2013>(fl.surfaceTension));
        break;
    }
    if (fl.adhesion > 0.0f) forces.push_back(std::make_unique<AdhesionAkinci2013>(fl.adhesion));
    return forces;
}

} // namespace sph
