#pragma once
/// @file TimeStep.h
/// The sub-step rule of the seed (section 4.1.2, code excerpt 1) and how a frame is split.

#include <algorithm>
#include <cmath>

namespace sph {

/// dt = scale * min(0.4 h / c_s, 0.25 sqrt(h m / max_i |F_i|)), and never above maxDt.
/// With F = m a the force term is 0.25 sqrt(h / max_i |a_i|). The thesis's rule has no
/// viscous limit; explicit viscosity is unstable beyond dt ~ h^2 / nu, so for a kinematic
/// viscosity nu > 0 the step is also kept below 0.125 (h/2)^2 / nu (Morris et al. 1997, with
/// the smoothing length h/2 of a kernel of support h). It only binds for very viscous fluids
/// (water-like 0.01 Pa s at h = 1.5 cm allows 0.7 s).
inline double stableTimeStep(double h, double speedOfSound, double maxAcceleration,
                             double scale, double maxDt, double kinematicViscosity = 0.0) {
    double dt = 0.4 * h / speedOfSound;
    if (maxAcceleration > 0.0) dt = std::min(dt, 0.25 * std::sqrt(h / maxAcceleration));
    if (kinematicViscosity > 0.0) dt = std::min(dt, 0.125 * 0.25 * h * h / kinematicViscosity);
    return std::min(scale * dt, maxDt);
}

/// Shortens dt so that sub-steps add up to exactly `remaining` (the time left in the frame):
/// the last step lands on the frame time, and a step that would leave a sliver shorter than
/// half a step is split evenly with the one before instead.
inline double clipToFrame(double dt, double remaining) {
    if (dt >= remaining) return remaining;
    if (dt > 0.5 * remaining) return 0.5 * remaining;
    return dt;
}

} // namespace sph
